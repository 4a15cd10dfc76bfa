#pragma once
// The quasi-static equilibrium of one FemModel, min_Y E(Y, l, X) (thesis (2.10)), by the Newton
// loop (NewtonLoop) on the model's FemNewtonProblem, and its sensitivities to the rest lengths
// (6.20)-(6.21). The loads (base, rest lengths) are set on the model by the caller.
#include <Eigen/Core>
#include <utility>

#include "softdrone/fem/fem_model.hpp"
#include "softdrone/fem/fem_newton_problem.hpp"
#include "softdrone/fem/newton_loop.hpp"

namespace softdrone {

class NewtonSolver {
 public:
  // MODEL must outlive the solver. MAKE_SOLVER: the linear solver (NewtonLoop's default if
  // empty: sparse Cholesky, split when large).
  explicit NewtonSolver(const FemModel& model, const NewtonOptions& options = {},
                        LinearSolverFactory make_solver = {});

  // Minimises from INITIAL (3N). The result is positions() whatever the status.
  SolveSummary solve(const Eigen::VectorXd& initial) { return m_loop.solve(initial); }
  const Eigen::VectorXd& positions() const { return m_loop.positions(); }
  const Eigen::VectorXd& gradient() const { return m_loop.gradient(); }
  const SolveSummary& summary() const { return m_loop.summary(); }
  const NewtonOptions& options() const { return m_loop.options(); }
  void set_options(const NewtonOptions& options) { m_loop.set_options(options); }
  void set_monitor(NewtonMonitor monitor) { m_loop.set_monitor(std::move(monitor)); }
  NewtonLoop& loop() { return m_loop; }
  // The pattern factorised: K's (low_rank_tendons, with tendons) or the full Hessian's.
  bool factorizes_low_rank() const { return m_loop.factorizes_low_rank(); }
  const LinearSolver& linear_solver() const { return m_loop.linear_solver(); }
  // Whether the factor is split in two halves and a separator (split_factorization_min_flops).
  bool splits_factor() const;
  // The analysis' flops of one factorisation and nonzeros of the factor.
  double factor_flops() const { return linear_solver().cost().flops; }
  double factor_nonzeros() const { return linear_solver().cost().nonzeros; }

  // dY/dl = -(d2E/dY2)^-1 d2E/dYdl (6.20)-(6.21) at the last converged solve (3N by #groups).
  // Throws ComputationError if the last solve did not converge or H is not positive definite.
  Eigen::MatrixXd actuator_jacobian();
  // dC/dl = dC/dY dY/dl for DC_DY (3N) with one solve: lambda = H^-1 dC/dY, dC/dl = -B^T lambda.
  Eigen::VectorXd adjoint_gradient(const Eigen::VectorXd& dc_dy);
  // H^-1 RHS (3N by k), H the exact Hessian at the last converged solve (NewtonLoop).
  Eigen::MatrixXd solve_at_solution(const Eigen::MatrixXd& rhs) {
    return m_loop.solve_at_solution(rhs);
  }

 private:
  FemNewtonProblem m_problem;  // holds the model
  NewtonLoop m_loop;
};

}  // namespace softdrone
