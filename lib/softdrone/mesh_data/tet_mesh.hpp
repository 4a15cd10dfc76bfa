#pragma once
// The plain mesh structs every module outside lib/softdrone/mesh and lib/softdrone/mold sees (no
// CGAL here).
#include <Eigen/Core>
#include <string>
#include <vector>

namespace softdrone {

// A tetrahedral mesh: NODES is #nodes by 3 rest positions (m); TETS is #tets by 4 zero-based
// node indices, positively oriented (det[x1-x0, x2-x0, x3-x0] > 0).
struct TetMesh {
  Eigen::MatrixXd nodes;
  Eigen::MatrixXi tets;
};

// A triangle surface: VERTICES is #vertices by 3 (m); FACES is #faces by 3, counter-clockwise
// seen from outside (outward normals).
struct TriMesh {
  Eigen::MatrixXd vertices;
  Eigen::MatrixXi faces;
};

// Six times the signed volume of tet T of MESH (positive when positively oriented).
double tet_signed_volume6(const TetMesh& mesh, int t);
// Total volume of MESH (m^3), the sum of signed tet volumes.
double mesh_volume(const TetMesh& mesh);

}  // namespace softdrone
