#include "softdrone/mesh/mesh_quality.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace softdrone {
std::array<Eigen::Vector3d, 4> tet_corners(const TetMesh& mesh, int t) {
  std::array<Eigen::Vector3d, 4> x;
  for (int k = 0; k < 4; ++k) x[static_cast<std::size_t>(k)] = mesh.nodes.row(mesh.tets(t, k));
  return x;
}

Eigen::Matrix<double, 6, 1> tet_dihedral_angles(const TetMesh& mesh, int t) {
  return tet_dihedral_angles(tet_corners(mesh, t));
}

namespace {
// The cosines of the six dihedral angles of the tet with corners X, at edges 01, 02, 03, 12, 13,
// 23.
Eigen::Matrix<double, 6, 1> dihedral_cosines(const std::array<Eigen::Vector3d, 4>& x) {
  static constexpr int kEdges[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2},
                                       {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  Eigen::Matrix<double, 6, 1> cosines;
  for (int e = 0; e < 6; ++e) {
    const auto& a = x[static_cast<std::size_t>(kEdges[e][0])];
    const auto& b = x[static_cast<std::size_t>(kEdges[e][1])];
    const auto& c = x[static_cast<std::size_t>(kEdges[e][2])];
    const auto& d = x[static_cast<std::size_t>(kEdges[e][3])];
    // The normals of the faces (a, b, c) and (a, b, d) turn the parts of c - a and d - a
    // perpendicular to the edge by the same quarter turn, so their angle is the dihedral angle.
    const Eigen::Vector3d n1 = (b - a).cross(c - a), n2 = (b - a).cross(d - a);
    cosines[e] = std::clamp(n1.dot(n2) / (n1.norm() * n2.norm()), -1.0, 1.0);
  }
  return cosines;
}
}  // namespace

Eigen::Matrix<double, 6, 1> tet_dihedral_angles(const std::array<Eigen::Vector3d, 4>& x) {
  return dihedral_cosines(x).array().acos();
}

double smallest_dihedral_angle(const std::array<Eigen::Vector3d, 4>& x) {
  return std::acos(dihedral_cosines(x).maxCoeff());
}

double tet_radius_edge_ratio(const TetMesh& mesh, int t) {
  const auto x = tet_corners(mesh, t);
  const Eigen::Vector3d a = x[1] - x[0], b = x[2] - x[0], c = x[3] - x[0];
  const Eigen::Vector3d centre =
      (a.squaredNorm() * b.cross(c) + b.squaredNorm() * c.cross(a) + c.squaredNorm() * a.cross(b)) /
      (2.0 * a.dot(b.cross(c)));
  double shortest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < 4; ++i) {
    for (std::size_t j = i + 1; j < 4; ++j) shortest = std::min(shortest, (x[i] - x[j]).norm());
  }
  return centre.norm() / shortest;
}

Eigen::VectorXd tet_min_dihedral_deg(const TetMesh& mesh) {
  Eigen::VectorXd out(mesh.tets.rows());
  for (Eigen::Index t = 0; t < out.size(); ++t)
    out[t] = tet_dihedral_angles(mesh, static_cast<int>(t)).minCoeff() * 180.0 / std::numbers::pi;
  return out;
}

MeshQuality mesh_quality(const TetMesh& mesh) {
  MeshQuality q;
  q.nodes = static_cast<int>(mesh.nodes.rows());
  q.tets = static_cast<int>(mesh.tets.rows());
  if (q.tets == 0) return q;
  double min_angle = std::numeric_limits<double>::infinity(), max_angle = 0.0;
  q.min_tet_volume = std::numeric_limits<double>::infinity();
  for (int t = 0; t < q.tets; ++t) {
    const auto angles = tet_dihedral_angles(mesh, t);
    min_angle = std::min(min_angle, angles.minCoeff());
    max_angle = std::max(max_angle, angles.maxCoeff());
    for (const double a : angles) {
      const int bin = static_cast<int>(a * 18.0 / std::numbers::pi);
      ++q.dihedral_histogram[static_cast<std::size_t>(std::clamp(bin, 0, 17))];
    }
    if (angles.minCoeff() < 10.0 * std::numbers::pi / 180.0) ++q.tets_below_10_deg;
    q.max_radius_edge_ratio = std::max(q.max_radius_edge_ratio, tet_radius_edge_ratio(mesh, t));
    const double v = tet_signed_volume6(mesh, t) / 6.0;
    q.volume += v;
    q.min_tet_volume = std::min(q.min_tet_volume, v);
  }
  q.min_dihedral_deg = min_angle * 180.0 / std::numbers::pi;
  q.max_dihedral_deg = max_angle * 180.0 / std::numbers::pi;
  return q;
}

}  // namespace softdrone
