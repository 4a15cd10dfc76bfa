#pragma once
// The sparse LinearSolvers of the FEM's Hessians. Each factorises P H P^T, P a fill-reducing
// ordering of H's pattern found at analyse() (PermutedPattern): CHOLMOD would otherwise transpose
// the matrix twice before every factorisation. Every CHOLMOD call runs in a SerialOpenMpScope.
#include <memory>

#include "softdrone/fem/linear_solver.hpp"
#include "softdrone/fem/permuted_pattern.hpp"
#include "softdrone/fem/schur_cholesky.hpp"
#include "softdrone/fem/supernodal_cholesky.hpp"

namespace softdrone {

// One CHOLMOD supernodal factor.
class CholmodSolver : public LinearSolver {
 public:
  const char* name() const override { return "cholmod"; }
  void analyse(const Eigen::SparseMatrix<double>& lower) override;
  // The analysis in the given order, storage allocated only if ALLOCATE (SparseCholeskySolver
  // first asks for the cost, then may not use this factor).
  void analyse(PermutedPattern order, bool allocate);
  void allocate_storage() { m_llt.allocate_values(); }
  bool factorise(const Eigen::SparseMatrix<double>& lower) override;
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const override;
  FactorCost cost() const override;
  const PermutedPattern& order() const { return m_order; }

 private:
  PermutedPattern m_order;
  SupernodalCholesky m_llt;
  FactorCost m_cost;  // CHOLMOD's analysis
};

// Two halves and a separator (SchurCholesky), on two threads when the body is solved alone.
class SchurSplitSolver : public LinearSolver {
 public:
  const char* name() const override { return "schur_split"; }
  // Throws ComputationError if the pattern's graph has no usable bisection.
  void analyse(const Eigen::SparseMatrix<double>& lower) override;
  void analyse(PermutedPattern order);
  bool factorise(const Eigen::SparseMatrix<double>& lower) override;
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const override;
  FactorCost cost() const override;

 private:
  PermutedPattern m_order;
  std::unique_ptr<SchurCholesky> m_split;
};

// One CHOLMOD factor, or the Schur split when one factor would cost at least SPLIT_MIN_FLOPS
// (CHOLMOD's analysis) and the graph bisects. The choice depends on the pattern only, never on
// the thread count, so the bits do not either. inf: never split.
class SparseCholeskySolver : public LinearSolver {
 public:
  explicit SparseCholeskySolver(double split_min_flops) : m_split_min_flops(split_min_flops) {}
  const char* name() const override { return m_chosen ? m_chosen->name() : "cholmod"; }
  void analyse(const Eigen::SparseMatrix<double>& lower) override;
  bool factorise(const Eigen::SparseMatrix<double>& lower) override {
    return m_chosen->factorise(lower);
  }
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const override { return m_chosen->solve(b); }
  FactorCost cost() const override { return m_chosen->cost(); }
  bool splits() const { return dynamic_cast<const SchurSplitSolver*>(m_chosen.get()) != nullptr; }

 private:
  double m_split_min_flops;
  std::unique_ptr<LinearSolver> m_chosen;
};

}  // namespace softdrone
