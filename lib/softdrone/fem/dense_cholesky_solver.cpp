#include "softdrone/fem/dense_cholesky_solver.hpp"

#include "softdrone/io/input_error.hpp"

namespace softdrone {

void DenseCholeskySolver::analyse(const Eigen::SparseMatrix<double>& lower) {
  m_size = lower.rows();
}

bool DenseCholeskySolver::factorise(const Eigen::SparseMatrix<double>& lower) {
  return factorise(Eigen::MatrixXd(lower));
}

bool DenseCholeskySolver::factorise(const Eigen::MatrixXd& h) {
  if (h.rows() != m_size || h.cols() != m_size)
    throw ComputationError("dense Cholesky: the matrix is not of the analysed size");
  m_llt.compute(h);
  // Eigen's LLT does not stop at a NaN pivot: a factor that is not finite is a failure too.
  return m_llt.info() == Eigen::Success && m_llt.matrixLLT().allFinite();
}

FactorCost DenseCholeskySolver::cost() const {
  const double n = static_cast<double>(m_size);
  return {n * n * n / 3.0, 0.5 * n * (n + 1.0)};
}

}  // namespace softdrone
