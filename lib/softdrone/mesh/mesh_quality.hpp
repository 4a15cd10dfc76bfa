#pragma once
// Element quality of a tetrahedral mesh: the numbers `softdrone mesh` reports.
#include <array>

#include "softdrone/mesh_data/tet_mesh.hpp"

namespace softdrone {

struct MeshQuality {
  int nodes = 0;
  int tets = 0;
  double min_dihedral_deg = 0.0;       // smallest of the six dihedral angles over all tets
  double max_dihedral_deg = 0.0;       // largest
  double max_radius_edge_ratio = 0.0;  // circumradius / shortest edge (regular tet: 0.612)
  double volume = 0.0;                 // m^3, sum of signed tet volumes
  double min_tet_volume = 0.0;         // m^3, smallest signed tet volume (> 0 when valid)
  // All 6 tets dihedral angles in 10-degree bins: [0, 10), [10, 20), ..., [170, 180].
  std::array<int, 18> dihedral_histogram{};
  int tets_below_10_deg = 0;  // tets with a dihedral angle below 10 degrees (slivers)
};

MeshQuality mesh_quality(const TetMesh& mesh);

// The corner positions of tet T of MESH.
std::array<Eigen::Vector3d, 4> tet_corners(const TetMesh& mesh, int t);
// The six dihedral angles (rad) of tet T, at edges 01, 02, 03, 12, 13, 23.
Eigen::Matrix<double, 6, 1> tet_dihedral_angles(const TetMesh& mesh, int t);
// The same for a tet with corners X.
Eigen::Matrix<double, 6, 1> tet_dihedral_angles(const std::array<Eigen::Vector3d, 4>& x);
// The smallest of them (rad), with one arc cosine.
double smallest_dihedral_angle(const std::array<Eigen::Vector3d, 4>& x);
// The smallest dihedral angle of every tet (degrees), for a per-cell field.
Eigen::VectorXd tet_min_dihedral_deg(const TetMesh& mesh);
// Circumradius over shortest edge of tet T.
double tet_radius_edge_ratio(const TetMesh& mesh, int t);

}  // namespace softdrone
