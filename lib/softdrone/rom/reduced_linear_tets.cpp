#include "softdrone/rom/reduced_linear_tets.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>

namespace softdrone {

ReducedLinearTets::ReducedLinearTets(const NeoHookeanEnergy& energy, const Eigen::VectorXd& rest,
                                     const Eigen::MatrixXd& basis, const ElementSample& sample)
    : m_mu(energy.mu()), m_lambda(energy.lambda()) {
  const auto count = static_cast<Eigen::Index>(sample.elements.size());
  const Eigen::Index r = basis.cols();
  m_g = RowMajorMatrix::Zero(9 * count, r);
  m_f0 = Eigen::VectorXd::Zero(9 * count);
  m_volume.resize(count);
  for (Eigen::Index k = 0; k < count; ++k) {
    const int e = sample.elements[static_cast<std::size_t>(k)];
    const Eigen::Matrix<double, 4, 3> grad = energy.shape_gradients(e);
    const auto nodes = energy.element_nodes(e);
    // (6.3): F = sum_a y_a grad N_a^T, so d F_ij / dq = sum_a Phi_{a i} grad N_a,j.
    for (int a = 0; a < 4; ++a)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
          const Eigen::Index row = 9 * k + i + 3 * j, node = 3 * nodes[static_cast<std::size_t>(a)];
          m_g.row(row) += grad(a, j) * basis.row(node + i);
          m_f0[row] += grad(a, j) * rest[node + i];
        }
    m_volume[k] = sample.weights[static_cast<std::size_t>(k)] * energy.rest_volume(e);
  }
  RowMajorMatrix scaled = m_g;
  for (Eigen::Index k = 0; k < count; ++k) scaled.middleRows(9 * k, 9) *= m_mu * m_volume[k];
  m_k_shear = scaled.transpose() * m_g;
  m_x.resize(10 * count, r);
  m_y.resize(10 * count, r);
}

double ReducedLinearTets::evaluate(const Eigen::VectorXd& q, Eigen::VectorXd* g, Eigen::MatrixXd* h,
                                   double& magnitude) const {
  const Eigen::Index count = m_volume.size();
  m_f.noalias() = m_g * q;
  m_f += m_f0;
  if (g) m_p.resize(9 * count);
  double total = 0.0;
  for (Eigen::Index k = 0; k < count; ++k) {
    const Eigen::Matrix3d f = Eigen::Map<const Eigen::Matrix3d>(m_f.data() + 9 * k);  // vec F
    const double volume = m_volume[k];
    const double e = volume * neo_hookean_density(f, m_mu, m_lambda);  // (6.5); inf if inverted
    if (!std::isfinite(e)) return std::numeric_limits<double>::infinity();
    total += e;
    magnitude += std::abs(e);
    if (g)  // (6.6)
      Eigen::Map<Eigen::Matrix3d>(m_p.data() + 9 * k) =
          volume * neo_hookean_stress(f, m_mu, m_lambda);
    if (!h) continue;
    const Eigen::Matrix3d a = f.inverse().transpose();  // F^-T
    const double log_j = std::log(f.determinant());
    const double shear = volume * (m_mu - m_lambda * log_j);
    const auto g_e = m_g.middleRows(9 * k, 9);
    // X's rows: vec M_j (M_j(:, col) = A^T dF_j(:, col)); Y's: vec M_j^T, i.e. row m + 3 n
    // holds M_j(n, m); then X scaled.
    for (int col = 0; col < 3; ++col)
      m_x.middleRows(10 * k + 3 * col, 3).noalias() = a.transpose() * g_e.middleRows(3 * col, 3);
    for (int col = 0; col < 3; ++col)
      for (int row = 0; row < 3; ++row)
        m_y.row(10 * k + col + 3 * row) = m_x.row(10 * k + row + 3 * col);
    m_x.middleRows(10 * k, 9) *= shear;
    m_y.row(10 * k + 9) = g_e.transpose() * Eigen::Map<const Eigen::Matrix<double, 9, 1>>(a.data());
    m_x.row(10 * k + 9) = volume * m_lambda * m_y.row(10 * k + 9);
  }
  if (g) g->noalias() += m_g.transpose() * m_p;
  if (h) {
    h->triangularView<Eigen::Lower>() += m_k_shear;
    h->triangularView<Eigen::Lower>() += m_x.transpose() * m_y;
  }
  return total;
}

}  // namespace softdrone
