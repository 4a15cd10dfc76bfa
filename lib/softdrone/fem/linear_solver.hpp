#pragma once
// The linear algebra behind the Newton loop: Cholesky factorisations of symmetric matrices H of
// one fixed sparsity pattern (analysed once, factorised at many iterates) and solves with them.
// Implementations: CholmodSolver (one supernodal factor), SchurSplitSolver (two halves and a
// separator on two threads), SparseCholeskySolver (picks one of those two by the factor's cost)
// and DenseCholeskySolver (small systems, e.g. a reduced model); LowRankUpdateSolver wraps any
// of them to solve with K + V V^T from a factor of K (Woodbury).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>
#include <memory>

namespace softdrone {

// The cost of one numeric factorisation as the symbolic analysis predicts it.
struct FactorCost {
  double flops = 0.0;     // floating-point operations
  double nonzeros = 0.0;  // entries of the factor
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  // A short name for reports ("cholmod", "schur_split", "dense").
  virtual const char* name() const = 0;
  // Symbolic analysis of the pattern of LOWER, the lower triangle of H (values ignored): the
  // ordering, the factor's structure and its storage. Once per pattern, before factorise().
  virtual void analyse(const Eigen::SparseMatrix<double>& lower) = 0;
  // LL^T of the H whose lower triangle is LOWER (@pre the analysed pattern). Returns whether H
  // is positive definite; solve() needs a factorisation that returned true.
  virtual bool factorise(const Eigen::SparseMatrix<double>& lower) = 0;
  // H^-1 B (n by k) with the last successful factorisation.
  virtual Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const = 0;
  virtual FactorCost cost() const = 0;
};

// Makes the solver for a Newton loop's Hessians (called again whenever the pattern changes).
using LinearSolverFactory = std::function<std::unique_ptr<LinearSolver>()>;

}  // namespace softdrone
