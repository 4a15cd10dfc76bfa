#include "softdrone/mesh_data/tet_mesh.hpp"

#include <Eigen/Dense>

namespace softdrone {

double tet_signed_volume6(const TetMesh& mesh, int t) {
  const Eigen::Vector3d x0 = mesh.nodes.row(mesh.tets(t, 0));
  Eigen::Matrix3d d;
  for (int k = 0; k < 3; ++k) d.col(k) = mesh.nodes.row(mesh.tets(t, k + 1)).transpose() - x0;
  return d.determinant();
}

double mesh_volume(const TetMesh& mesh) {
  double volume = 0.0;
  for (int t = 0; t < mesh.tets.rows(); ++t) volume += tet_signed_volume6(mesh, t);
  return volume / 6.0;
}

}  // namespace softdrone
