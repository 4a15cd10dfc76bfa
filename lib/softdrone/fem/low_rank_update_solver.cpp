#include "softdrone/fem/low_rank_update_solver.hpp"

namespace softdrone {

bool LowRankUpdateSolver::factorise(const Eigen::SparseMatrix<double>& k_lower,
                                    const Eigen::MatrixXd& v) {
  m_factorised = m_k->factorise(k_lower);
  if (!m_factorised) return false;
  m_v = v;
  if (m_v.cols() == 0) return true;
  m_w = m_k->solve(m_v);
  Eigen::MatrixXd s = m_v.transpose() * m_w;
  s = 0.5 * (s + s.transpose()).eval();
  s.diagonal().array() += 1.0;
  m_capacitance.compute(s);
  m_factorised = m_w.allFinite() && m_capacitance.info() == Eigen::Success;
  return m_factorised;
}

Eigen::MatrixXd LowRankUpdateSolver::solve(const Eigen::MatrixXd& b) const {
  Eigen::MatrixXd z = m_k->solve(b);
  if (m_v.cols() > 0) z -= m_w * m_capacitance.solve(m_v.transpose() * z).eval();
  return z;
}

}  // namespace softdrone
