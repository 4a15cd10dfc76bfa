#pragma once
// Bodies that are translated copies of an earlier body: the same mesh in the same orientation,
// moved only (Design 2's fingers 1 and 3 beside 0 and 2), with the same pins, tendons (nodes,
// groups, stiffness, smoothing, anchors) and contact surfaces. Every energy of a body is
// invariant under a translation of it and its pins' targets (elastic, tendons, anchors and
// self-contact depend on differences of positions; gravity changes by a constant), so under a
// scene's shared loads (rest lengths of the same groups, gravity, the base's acceleration and
// pose) a copy's equilibrium is its twin's moved by the same translation, and the two have the
// same Hessian and rest-length derivatives there (thesis (6.20)). EquilibriumSolver solves the
// twin and starts the copy at the moved answer, where the copy's own Newton check confirms it.
#include <Eigen/Core>
#include <vector>

#include "softdrone/fem/fem_model.hpp"

namespace softdrone {

// Per body of BODIES, the first earlier body it is a translated copy of (a body that is no copy
// itself), or -1: equal tets (and 10-node tets), pins, fingertips, tendons and contact surfaces,
// equal frame rotations, and rest positions that differ by one translation to within 1e-12 of
// the mesh's extent. (The IK's find_translated_copies, ik/translated_copies.hpp, is this too.)
std::vector<int> translated_twins(const std::vector<FemBody>& bodies);

// The translation from TWIN's rest positions to COPY's (base frame, m): their first nodes'.
Eigen::Vector3d rest_translation(const FemBody& copy, const FemBody& twin);

}  // namespace softdrone
