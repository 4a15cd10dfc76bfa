#include "softdrone/fem/tendon_anchor_energy.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <string>

#include "softdrone/io/input_error.hpp"

namespace softdrone {

TendonAnchor anchor_around(const Eigen::MatrixXd& nodes, const Eigen::MatrixXi& elements,
                           int attachment, double radius) {
  TendonAnchor a;
  a.attachment = attachment;
  const Eigen::RowVector3d centre = nodes.row(attachment);
  for (Eigen::Index n = 0; n < nodes.rows(); ++n)
    if (n != attachment && (nodes.row(n) - centre).norm() <= radius)
      a.nodes.push_back(static_cast<int>(n));
  if (a.nodes.size() < 4) {
    a.nodes.clear();
    for (Eigen::Index e = 0; e < elements.rows(); ++e)
      if ((elements.row(e).array() == attachment).any())
        for (Eigen::Index k = 0; k < elements.cols(); ++k)
          if (elements(e, k) != attachment) a.nodes.push_back(elements(e, k));
    std::sort(a.nodes.begin(), a.nodes.end());
    a.nodes.erase(std::unique(a.nodes.begin(), a.nodes.end()), a.nodes.end());
  }
  const auto m = static_cast<Eigen::Index>(a.nodes.size());
  if (m < 4)
    throw ComputationError("tendon anchor at node " + std::to_string(attachment) + ": only " +
                           std::to_string(m) + " nodes around it");
  // The weights nearest the uniform ones with sum w = 1 and sum w x = x_a: w = u + A^T z for
  // A = [x_i; 1] (4 x m), A A^T z = b - A u.
  Eigen::MatrixXd a_matrix(4, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    a_matrix.block<3, 1>(0, i) = nodes.row(a.nodes[static_cast<std::size_t>(i)]).transpose();
    a_matrix(3, i) = 1.0;
  }
  Eigen::Vector4d b;
  b << centre.transpose(), 1.0;
  const Eigen::VectorXd uniform = Eigen::VectorXd::Constant(m, 1.0 / static_cast<double>(m));
  const Eigen::Vector4d z = (a_matrix * a_matrix.transpose())
                                .completeOrthogonalDecomposition()
                                .solve(b - a_matrix * uniform);
  const Eigen::VectorXd w = uniform + a_matrix.transpose() * z;
  if ((a_matrix * w - b).norm() > 1e-9 * (1.0 + centre.norm()))
    throw ComputationError("tendon anchor at node " + std::to_string(attachment) +
                           ": its nodes cannot be centred on it");
  a.weights.assign(w.data(), w.data() + m);
  return a;
}

TendonAnchorEnergy::TendonAnchorEnergy(std::vector<TendonAnchor> anchors, double stiffness)
    : m_anchors(std::move(anchors)), m_stiffness(stiffness) {
  if (!(stiffness > 0.0)) throw InputError("tendon anchor stiffness must be in (0, inf) N/m");
  for (const TendonAnchor& a : m_anchors) {
    std::vector<int> element{a.attachment};
    element.insert(element.end(), a.nodes.begin(), a.nodes.end());
    m_element_nodes.push_back(std::move(element));
  }
}

double TendonAnchorEnergy::element_eval(int e, const double* x, double* gradient, double* hessian,
                                        bool /*project_psd*/) const {
  // E = k/2 |r|^2, r = sum_j c_j y_j with c = (1, -w_1, ..., -w_m): gradient k c_j r, Hessian
  // k c c^T (x) I (PSD).
  const TendonAnchor& a = m_anchors[static_cast<std::size_t>(e)];
  const std::size_t n = a.nodes.size() + 1;
  std::vector<double> c(n, 1.0);
  for (std::size_t i = 1; i < n; ++i) c[i] = -a.weights[i - 1];
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < n; ++j) r += c[j] * Eigen::Map<const Eigen::Vector3d>(x + 3 * j);
  if (gradient)
    for (std::size_t j = 0; j < n; ++j)
      Eigen::Map<Eigen::Vector3d>(gradient + 3 * j) = m_stiffness * c[j] * r;
  if (hessian) {
    const auto size = static_cast<Eigen::Index>(3 * n);
    Eigen::Map<Eigen::MatrixXd> h(hessian, size, size);
    h.setZero();
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        h.block<3, 3>(static_cast<Eigen::Index>(3 * i), static_cast<Eigen::Index>(3 * j))
            .diagonal()
            .setConstant(m_stiffness * c[i] * c[j]);
  }
  return 0.5 * m_stiffness * r.squaredNorm();
}

}  // namespace softdrone
