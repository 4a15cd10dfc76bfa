#include "softdrone/dynamics/mass_matrix.hpp"

#include <array>
#include <cmath>
#include <vector>

#include "softdrone/fem/tet_quadrature.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

double tet_volume(const Eigen::MatrixXd& nodes, const int* corners) {
  const Eigen::Vector3d a = nodes.row(corners[0]).transpose();
  const Eigen::Matrix3d edges =
      (Eigen::Matrix3d() << nodes.row(corners[1]).transpose() - a,
       nodes.row(corners[2]).transpose() - a, nodes.row(corners[3]).transpose() - a)
          .finished();
  return std::abs(edges.determinant()) / 6.0;
}

// The 10 quadratic shape functions at barycentric point L, VTK_QUADRATIC_TETRA order: corners
// L_i (2 L_i - 1), then 4 L_i L_j on the edges (0,1), (1,2), (2,0), (0,3), (1,3), (2,3).
Eigen::Matrix<double, 10, 1> quadratic_shape(const Eigen::Vector4d& l) {
  static constexpr int kEdges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  Eigen::Matrix<double, 10, 1> n;
  for (int i = 0; i < 4; ++i) n[i] = l[i] * (2.0 * l[i] - 1.0);
  for (int k = 0; k < 6; ++k) n[4 + k] = 4.0 * l[kEdges[k][0]] * l[kEdges[k][1]];
  return n;
}

// integral of N_a N_b dV / V over one 10-node tet (the same for every straight-sided tet).
Eigen::Matrix<double, 10, 10> quadratic_reference_mass() {
  const TetQuadrature& rule = tet_quadrature_degree5();
  Eigen::Matrix<double, 10, 10> m = Eigen::Matrix<double, 10, 10>::Zero();
  for (std::size_t q = 0; q < rule.points.size(); ++q) {
    const Eigen::Matrix<double, 10, 1> n = quadratic_shape(rule.points[q]);
    m += rule.weights[q] * n * n.transpose();
  }
  return m;
}

}  // namespace

Eigen::SparseMatrix<double> scalar_mass_matrix(const FemBody& body, double density) {
  if (!(density > 0.0) || !std::isfinite(density))
    throw InputError("mass matrix: density must be positive and finite (kg/m^3), got " +
                     std::to_string(density));
  const Eigen::MatrixXd& nodes = body.mesh.nodes;
  const bool quadratic = body.quadratic_tets.rows() > 0;
  const int per_tet = quadratic ? 10 : 4;
  const Eigen::Index num_tets = quadratic ? body.quadratic_tets.rows() : body.mesh.tets.rows();
  Eigen::Matrix<double, 10, 10> reference = Eigen::Matrix<double, 10, 10>::Zero();
  if (quadratic) {
    reference = quadratic_reference_mass();
  } else {
    reference.topLeftCorner<4, 4>().setConstant(1.0 / 20.0);
    reference.topLeftCorner<4, 4>().diagonal().setConstant(2.0 / 20.0);
  }
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(num_tets * per_tet * per_tet));
  for (Eigen::Index t = 0; t < num_tets; ++t) {
    std::array<int, 10> local{};
    for (int a = 0; a < per_tet; ++a)
      local[static_cast<std::size_t>(a)] =
          quadratic ? body.quadratic_tets(t, a) : body.mesh.tets(t, a);
    const double mass = density * tet_volume(nodes, local.data());
    for (int a = 0; a < per_tet; ++a)
      for (int b = 0; b < per_tet; ++b)
        entries.emplace_back(local[static_cast<std::size_t>(a)], local[static_cast<std::size_t>(b)],
                             mass * reference(a, b));
  }
  Eigen::SparseMatrix<double> m(nodes.rows(), nodes.rows());
  m.setFromTriplets(entries.begin(), entries.end());
  return m;
}

Eigen::SparseMatrix<double> consistent_mass_matrix(const FemBody& body, double density) {
  const Eigen::SparseMatrix<double> scalar = scalar_mass_matrix(body, density);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(3 * scalar.nonZeros()));
  for (Eigen::Index j = 0; j < scalar.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(scalar, j); it; ++it)
      if (it.row() >= it.col())
        for (Eigen::Index d = 0; d < 3; ++d)
          entries.emplace_back(3 * it.row() + d, 3 * it.col() + d, it.value());
  Eigen::SparseMatrix<double> m(3 * scalar.rows(), 3 * scalar.cols());
  m.setFromTriplets(entries.begin(), entries.end());
  return m;
}

}  // namespace softdrone
