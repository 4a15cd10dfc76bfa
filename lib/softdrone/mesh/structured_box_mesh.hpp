#pragma once
// A structured tetrahedral mesh of an axis-aligned box, for tests and benchmarks.
#include <Eigen/Core>

#include "softdrone/mesh_data/tet_mesh.hpp"

namespace softdrone {

// Meshes the box [0, size.x] x [0, size.y] x [0, size.z] with CELLS.x * CELLS.y * CELLS.z
// hexahedral cells of six positively oriented tets each (Kuhn subdivision, conforming across
// cells). Nodes are numbered x fastest: node (i, j, k) has index i + (nx+1) (j + (ny+1) k).
TetMesh structured_box_mesh(const Eigen::Vector3d& size, const Eigen::Vector3i& cells);

}  // namespace softdrone
