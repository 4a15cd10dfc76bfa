#pragma once
// The FEM gripper's nodes as its loads on the drone see them (the flight's load, the Theorem-2
// torque curve): lumped masses (6.19), a quarter of density * volume of every tet on each of
// its corners, and rest positions, per body or assembled over the scene's bodies (body 0's
// nodes, then body 1's, ...; the order of EquilibriumSolver and ReducedScene positions).
#include <Eigen/Core>

#include "softdrone/fem/fem_scene.hpp"

namespace softdrone {

Eigen::VectorXd lumped_node_masses(const FemBody& body, double density);
Eigen::VectorXd lumped_node_masses(const FemScene& scene);
// Rest positions in the base frame (#nodes by 3), assembled.
Eigen::MatrixXd rest_node_positions(const FemScene& scene);

}  // namespace softdrone
