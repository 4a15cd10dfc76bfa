// GCC 12 reports a false -Wnull-dereference inside Eigen's CHOLMOD wrapper (Eigen/SparseCore
// SparseRef of a compressed matrix, after inlining).
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include "softdrone/fem/sparse_cholesky_solver.hpp"

#include <utility>

#include "softdrone/fem/serial_openmp_scope.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {

void CholmodSolver::analyse(const Eigen::SparseMatrix<double>& lower) {
  analyse(PermutedPattern(lower), true);
}

void CholmodSolver::analyse(PermutedPattern order, bool allocate) {
  m_order = std::move(order);
  m_llt.analyze_ordered(m_order.permuted(), allocate);
  m_cost = {m_llt.cholmod().fl, m_llt.cholmod().lnz};
}

bool CholmodSolver::factorise(const Eigen::SparseMatrix<double>& lower) {
  const SerialOpenMpScope serial;  // CHOLMOD 3 opens a 4-thread team per supernode
  m_llt.factorize(m_order.gather(lower));
  return m_llt.info() == Eigen::Success;
}

Eigen::MatrixXd CholmodSolver::solve(const Eigen::MatrixXd& b) const {
  // Single-threaded: OpenBLAS's 2-thread dgemv in CHOLMOD's supernodal solve would change the
  // bits with the thread count.
  const SerialOpenMpScope serial;
  return m_order.from_permuted(m_llt.solve(m_order.to_permuted(b)));
}

FactorCost CholmodSolver::cost() const {
  return m_cost;
}

void SchurSplitSolver::analyse(const Eigen::SparseMatrix<double>& lower) {
  analyse(PermutedPattern(lower));
}

void SchurSplitSolver::analyse(PermutedPattern order) {
  m_order = std::move(order);
  m_split = std::make_unique<SchurCholesky>(m_order.permuted());
}

bool SchurSplitSolver::factorise(const Eigen::SparseMatrix<double>& lower) {
  return m_split->factorize(m_order.gather(lower));  // its halves run in serial scopes
}

Eigen::MatrixXd SchurSplitSolver::solve(const Eigen::MatrixXd& b) const {
  return m_order.from_permuted(m_split->solve(m_order.to_permuted(b)));
}

FactorCost SchurSplitSolver::cost() const {
  return {m_split->flops(), m_split->nonzeros()};
}

void SparseCholeskySolver::analyse(const Eigen::SparseMatrix<double>& lower) {
  auto one = std::make_unique<CholmodSolver>();
  one->analyse(PermutedPattern(lower), false);
  if (one->cost().flops >= m_split_min_flops) {
    auto split = std::make_unique<SchurSplitSolver>();
    try {
      split->analyse(one->order());
      m_chosen = std::move(split);
      return;
    } catch (const ComputationError&) {
      // no usable bisection: one factor
    }
  }
  one->allocate_storage();
  m_chosen = std::move(one);
}

}  // namespace softdrone
