#pragma once
// The gripper as placed copies of one meshed finger (FingerDesign::finger_placements).
#include <Eigen/Geometry>
#include <vector>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/mesh/finger_mesh.hpp"

namespace softdrone {

// Copies of MESH moved by the rigid TRANSFORMS (rotations keep tets positively oriented), node
// blocks in transform order: copy c's node n has index c * #nodes + n.
TetMesh place_copies(const TetMesh& mesh, const std::vector<Eigen::Isometry3d>& transforms);

// The finger_count fingers of DESIGN in the gripper frame, with each copy's pins, fingertips and
// tendons (in copy order) renumbered into the assembly.
FingerMesh mesh_gripper(const FingerMesh& finger, const FingerDesign& design);

}  // namespace softdrone
