#pragma once
// LL^T of a small dense symmetric matrix (Eigen): the LinearSolver of systems whose Hessian has
// no useful sparsity, such as a reduced-order model's r by r one.
#include <Eigen/Cholesky>

#include "softdrone/fem/linear_solver.hpp"

namespace softdrone {

class DenseCholeskySolver : public LinearSolver {
 public:
  const char* name() const override { return "dense"; }
  void analyse(const Eigen::SparseMatrix<double>& lower) override;
  bool factorise(const Eigen::SparseMatrix<double>& lower) override;
  // The same from the dense matrix itself (its lower triangle is read).
  bool factorise(const Eigen::MatrixXd& h);
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const override { return m_llt.solve(b); }
  FactorCost cost() const override;

 private:
  Eigen::Index m_size = 0;
  Eigen::LLT<Eigen::MatrixXd, Eigen::Lower> m_llt;
};

}  // namespace softdrone
