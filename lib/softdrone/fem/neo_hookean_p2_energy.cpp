#include "softdrone/fem/neo_hookean_p2_energy.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "softdrone/fem/neo_hookean_point.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/mesh/quadratic_tet_mesh.hpp"

namespace softdrone {
namespace {

using Matrix30d = Eigen::Matrix<double, 30, 30>;

// Values of the 10 shape functions at barycentric L: corners L_a (2 L_a - 1), edges 4 L_i L_j.
Eigen::Matrix<double, 10, 1> shape_values(const Eigen::Vector4d& l) {
  Eigen::Matrix<double, 10, 1> n;
  for (int a = 0; a < 4; ++a) n[a] = l[a] * (2.0 * l[a] - 1.0);
  for (int k = 0; k < 6; ++k)
    n[4 + k] = 4.0 * l[kQuadraticTetEdges[k][0]] * l[kQuadraticTetEdges[k][1]];
  return n;
}

// dN_a / dL_k at barycentric L (the L_k treated as independent; each is affine in X).
Eigen::Matrix<double, 10, 4> shape_derivatives(const Eigen::Vector4d& l) {
  Eigen::Matrix<double, 10, 4> d = Eigen::Matrix<double, 10, 4>::Zero();
  for (int a = 0; a < 4; ++a) d(a, a) = 4.0 * l[a] - 1.0;
  for (int k = 0; k < 6; ++k) {
    const int i = kQuadraticTetEdges[k][0], j = kQuadraticTetEdges[k][1];
    d(4 + k, i) = 4.0 * l[j];
    d(4 + k, j) = 4.0 * l[i];
  }
  return d;
}

}  // namespace

NeoHookeanP2Energy::NeoHookeanP2Energy(const Eigen::MatrixXd& nodes, const Eigen::MatrixXi& tets,
                                       const Material& material, const TetQuadrature& quadrature)
    : m_mu(material.mu()), m_lambda(material.lambda()), m_quadrature(quadrature) {
  if (tets.rows() > 0 && tets.cols() != 10)
    throw InputError("10-node tets expected, got " + std::to_string(tets.cols()) + " per tet");
  for (const Eigen::Vector4d& l : m_quadrature.points) m_dn_dl.push_back(shape_derivatives(l));
  const auto count = static_cast<std::size_t>(tets.rows());
  m_tets.resize(10 * count);
  m_grad_l.resize(count);
  m_rest_volume.resize(count);
  for (int t = 0; t < static_cast<int>(count); ++t) {
    for (int a = 0; a < 10; ++a) {
      const int node = tets(t, a);
      if (node < 0 || node >= nodes.rows())
        throw InputError("tet " + std::to_string(t) + " has node index " + std::to_string(node) +
                         " outside [0, " + std::to_string(nodes.rows()) + ")");
      m_tets[static_cast<std::size_t>(10 * t + a)] = node;
    }
    Eigen::Matrix3d dm;
    for (int c = 0; c < 3; ++c)
      dm.col(c) = (nodes.row(tets(t, c + 1)) - nodes.row(tets(t, 0))).transpose();
    const double det = dm.determinant();
    if (!(det > 0.0))
      throw InputError("tet " + std::to_string(t) +
                       " is degenerate or not positively oriented (6 V = " + std::to_string(det) +
                       ")");
    for (int k = 0; k < 6; ++k) {
      const Eigen::RowVector3d a = nodes.row(tets(t, kQuadraticTetEdges[k][0]));
      const Eigen::RowVector3d b = nodes.row(tets(t, kQuadraticTetEdges[k][1]));
      if ((nodes.row(tets(t, 4 + k)) - 0.5 * (a + b)).norm() > 1e-9 * (b - a).norm())
        throw InputError("tet " + std::to_string(t) + ": edge node " +
                         std::to_string(tets(t, 4 + k)) +
                         " is not at the midpoint of its edge (curved tets are not supported)");
    }
    // L_k = (Dm^-1 (X - X0))_k for k = 1..3, L0 = 1 - L1 - L2 - L3.
    const Eigen::Matrix3d dm_inv = dm.inverse();
    Eigen::Matrix<double, 4, 3>& g = m_grad_l[static_cast<std::size_t>(t)];
    g.bottomRows<3>() = dm_inv;
    g.row(0) = -dm_inv.colwise().sum();
    m_rest_volume[static_cast<std::size_t>(t)] = det / 6.0;  // (6.4)
  }
}

Eigen::Matrix<double, 10, 3> NeoHookeanP2Energy::shape_gradients(int e, std::size_t q) const {
  return m_dn_dl[q] * m_grad_l[static_cast<std::size_t>(e)];
}

double NeoHookeanP2Energy::min_volume_ratio(int e, const double* x) const {
  const Eigen::Map<const Eigen::Matrix<double, 3, 10>> nodes(x);
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t q = 0; q < m_dn_dl.size(); ++q)
    lowest = std::min(lowest, (nodes * shape_gradients(e, q)).determinant());
  return lowest;
}

double NeoHookeanP2Energy::element_eval(int e, const double* x, double* gradient, double* hessian,
                                        bool project_psd) const {
  const Eigen::Map<const Eigen::Matrix<double, 3, 10>> nodes(x);
  const double volume = m_rest_volume[static_cast<std::size_t>(e)];
  const bool want_gradient = gradient != nullptr, want_hessian = hessian != nullptr;
  double energy = 0.0;
  Eigen::Matrix<double, 3, 10> g = Eigen::Matrix<double, 3, 10>::Zero();
  Matrix30d h;
  if (want_hessian) h.setZero();
  for (std::size_t q = 0; q < m_dn_dl.size(); ++q) {
    const Eigen::Matrix<double, 10, 3> grad_n = shape_gradients(e, q);
    const Eigen::Matrix3d F = nodes * grad_n;  // (6.3) at the point
    const NeoHookeanPoint p =
        neo_hookean_point(F, m_mu, m_lambda, want_gradient, want_hessian, project_psd);
    if (!std::isfinite(p.psi)) return std::numeric_limits<double>::infinity();
    const double w = volume * m_quadrature.weights[q];
    energy += w * p.psi;
    if (want_gradient) g.noalias() += w * p.stress * grad_n.transpose();  // (6.7) per point
    if (want_hessian) {
      // H += w G^T C G with dvec(F)_{i+3j} / dx_{3a+m} = d_im gradN_a,j (6.8), (6.10).
      const auto& c = p.tangent;
      Eigen::Matrix<double, 9, 30> cg;
      for (int b = 0; b < 10; ++b)
        for (int n = 0; n < 3; ++n)
          cg.col(3 * b + n) =
              c.col(n) * grad_n(b, 0) + c.col(n + 3) * grad_n(b, 1) + c.col(n + 6) * grad_n(b, 2);
      for (int a = 0; a < 10; ++a)
        for (int m = 0; m < 3; ++m)
          h.row(3 * a + m) += w * (grad_n(a, 0) * cg.row(m) + grad_n(a, 1) * cg.row(m + 3) +
                                   grad_n(a, 2) * cg.row(m + 6));
    }
  }
  if (want_gradient) Eigen::Map<Eigen::Matrix<double, 3, 10>>{gradient} = g;
  if (want_hessian) Eigen::Map<Matrix30d>{hessian} = h;
  return energy;
}

Eigen::VectorXd NeoHookeanP2Energy::consistent_load_weights(int num_nodes, double density) const {
  Eigen::VectorXd weights = Eigen::VectorXd::Zero(num_nodes);
  // Integral of N_a over the tet / V: the quadrature of the element (degree >= 2, exact for the
  // quadratic N_a of a straight-sided tet): -1/20 per corner, 1/5 per edge node.
  Eigen::Matrix<double, 10, 1> fraction = Eigen::Matrix<double, 10, 1>::Zero();
  for (std::size_t q = 0; q < m_quadrature.points.size(); ++q)
    fraction += m_quadrature.weights[q] * shape_values(m_quadrature.points[q]);
  for (int t = 0; t < num_elements(); ++t)
    for (int a = 0; a < 10; ++a)
      weights[m_tets[static_cast<std::size_t>(10 * t + a)]] +=
          density * m_rest_volume[static_cast<std::size_t>(t)] * fraction[a];
  return weights;
}

}  // namespace softdrone
