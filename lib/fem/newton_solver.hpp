#pragma once
// Newton's method for the quasi-static equilibrium of one FemModel, min_Y E(Y, l, X) (thesis
// (2.10)), with CHOLMOD: the symbolic analysis of the fixed Hessian pattern is done once and
// reused across iterations and solves. When the Hessian is not positive definite the iteration
// falls back to per-element PSD projection (and, if still singular, a diagonal shift). The
// backtracking line search never accepts an inverted element (det F <= 0) or a non-finite energy.
// Convergence: |grad E|_2 <= tolerance * load scale, where the load scale is the largest 2-norm
// of the external (gravity), tendon and pin forces at the iterate (mu V^(2/3) if all vanish).
#include <Eigen/CholmodSupport>
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>

#include "fem/fem_model.hpp"

namespace softdrone {

struct NewtonOptions {
  double tolerance = 1e-9;  // relative force residual
  int max_iterations = 100;
  int max_line_search_steps = 40;  // halvings of the step
  double armijo = 1e-4;            // sufficient-decrease constant
  bool is_valid(std::string* error = nullptr) const;
};

enum class SolveStatus { converged, max_iterations, line_search_failed, inverted_input };
const char* to_string(SolveStatus status);

struct SolveSummary {
  SolveStatus status = SolveStatus::max_iterations;
  double residual = 0.0;         // |grad E| / load scale at the returned configuration
  double load_scale = 0.0;       // N
  int iterations = 0;            // Newton steps taken
  int projected_iterations = 0;  // of which needed the PSD fallback
  double solve_seconds = 0.0;
  bool converged() const { return status == SolveStatus::converged; }
  std::string report() const;  // one line
};

class NewtonSolver {
 public:
  // MODEL must outlive the solver; its loads (base, rest lengths) are set by the caller.
  NewtonSolver(const FemModel& model, const NewtonOptions& options = {});

  // Minimises from INITIAL (3N). The result is positions() whatever the status.
  SolveSummary solve(const Eigen::VectorXd& initial);
  const Eigen::VectorXd& positions() const { return m_y; }
  const Eigen::VectorXd& gradient() const { return m_g; }
  const SolveSummary& summary() const { return m_summary; }
  const NewtonOptions& options() const { return m_options; }
  void set_options(const NewtonOptions& options) { m_options = options; }

  // dY/dl = -(d2E/dY2)^-1 d2E/dYdl (6.20)-(6.21) at the last converged solve (3N by #groups).
  // Throws ComputationError if the last solve did not converge or the Hessian there is not
  // positive definite (the equilibrium is then not a strict minimum and dY/dl is undefined).
  Eigen::MatrixXd actuator_jacobian();
  // dC/dl = dC/dY dY/dl for DC_DY (3N) with one solve: lambda = H^-1 dC/dY, dC/dl = -B^T lambda.
  Eigen::VectorXd adjoint_gradient(const Eigen::VectorXd& dc_dy);

 private:
  double load_scale(const Eigen::VectorXd& y) const;
  bool factorize(const Eigen::SparseMatrix<double>& h);
  void factorize_at_solution();

  const FemModel& m_model;
  NewtonOptions m_options;
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> m_llt;
  Eigen::SparseMatrix<double> m_h;
  Eigen::VectorXd m_y, m_g;
  SolveSummary m_summary;
  bool m_factor_at_solution = false;  // m_llt holds the exact Hessian at m_y
};

}  // namespace softdrone
