#pragma once
// Newton's method for min_y E(y) of a NewtonProblem (the FEM's quasi-static equilibrium, thesis
// (2.10), or a reduced model's), on any LinearSolver. The Hessian H = K + U D U^T is factorised
// as K with the low-rank terms by Woodbury (LowRankUpdateSolver), or whole. When H is not
// positive definite the iteration falls back to per-element PSD projection (and, if still
// singular, a diagonal shift). Inexact Newton with a lagged factor: while a factor of an earlier
// Hessian is at hand, the step is first sought by CG preconditioned with it. The backtracking
// line search never accepts an inadmissible state (energy not finite); when it finds none, a
// problem with configuration-dependent couplings (contact candidates, prepare()) is prepared
// again along the step, and if that widened its pattern the iteration is repeated (at most
// three times a solve) before the solve ends line_search_failed.
// Convergence: |grad E|_2 <= tolerance * load scale, the load scale being the problem's
// (the largest load at the iterate), at least force_floor, or the reference force if neither.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "softdrone/fem/fem_model.hpp"
#include "softdrone/fem/linear_solver.hpp"
#include "softdrone/fem/low_rank_update_solver.hpp"
#include "softdrone/fem/newton_problem.hpp"

namespace softdrone {

struct NewtonOptions {
  double tolerance = 1e-9;  // relative force residual
  int max_iterations = 100;
  int max_line_search_steps = 40;  // halvings of the step
  double armijo = 1e-4;            // sufficient-decrease constant
  // Inexact Newton with a lagged factor: while a factor of an earlier Hessian (of this or a
  // previous solve) is at hand, the Newton system is first solved by conjugate gradients
  // preconditioned with it; only when that does not reach the forcing tolerance within the
  // budget (about a factorisation's worth of triangular solves), or meets negative curvature,
  // is the current Hessian factorised. false: factorise at every iteration (plain Newton).
  bool reuse_factorization = true;
  // N: the load scale of the convergence test is never below this. For a body whose loads are
  // tiny (a 1e-2 kg/m^3 gripper: 1e-5 N) the round-off of the pin springs (~1e-12 N per pin)
  // would otherwise sit above tolerance * load; 0 = no floor.
  double force_floor = 0.0;
  // Factorise H = K + U D U^T without the low-rank terms (the taut tendons' dense rank-one
  // terms (6.15): a 6.7 times cheaper factor for a Design 2 finger) and solve with H exactly by
  // Woodbury (k extra solves per factorisation). false: factorise H on its full pattern.
  bool low_rank_tendons = true;
  // The default (sparse) linear solver: a factor of at least this many flops is computed as two
  // halves and a separator on two threads (SchurSplitSolver), smaller ones by one CHOLMOD
  // factor (SparseCholeskySolver). inf: never.
  double split_factorization_min_flops = 5e8;
  // s: an equilibrium solve (EquilibriumSolver: the direct attempt and any continuation) still
  // unconverged after this long ends with status time_limit. inf: no limit.
  double time_limit_s = 120.0;
  // When the direct Newton solve of a body stalls, EquilibriumSolver continues in the rest
  // lengths and the loads from the nearest solved state (fem/equilibrium_continuation.hpp).
  bool continuation = true;
  // Polled before every Newton iteration on the thread running it (EquilibriumSolver runs
  // bodies on worker threads too): true ends the solve with status cancelled, as does the
  // continuation around it. Empty: never (the Python module's Ctrl-C, python/src/interrupt.hpp).
  std::function<bool()> cancel;
  bool is_valid(std::string* error = nullptr) const;
};

enum class SolveStatus {
  converged,
  max_iterations,
  line_search_failed,    // no step along the Newton direction lowers the energy
  factorization_failed,  // the Hessian stayed singular after projection and diagonal shifts
  inverted_input,        // the start is inadmissible
  stalled,               // the residual stopped contracting (and continuation, if on, stalled too)
  time_limit,            // not converged within time_limit_s
  cancelled,             // NewtonOptions::cancel asked to stop
};
const char* to_string(SolveStatus status);

struct SolveSummary {
  SolveStatus status = SolveStatus::max_iterations;
  double residual = 0.0;         // |grad E| / load scale at the returned configuration
  double load_scale = 0.0;       // N
  int iterations = 0;            // Newton steps taken
  int projected_iterations = 0;  // of which needed the PSD fallback
  int factorizations = 0;        // numeric factorisations (the dominant cost)
  int pcg_iterations = 0;        // conjugate-gradient iterations with a lagged factor
  double solve_seconds = 0.0;
  // How it got there: 0 continuation steps = the direct Newton solve from the start given.
  int continuation_steps = 0;  // accepted steps of the homotopy (EquilibriumSolver)
  int rejected_steps = 0;      // continuation steps retried with a shorter step
  bool converged() const { return status == SolveStatus::converged; }
  bool continued() const { return continuation_steps > 0; }
  std::string report() const;  // one line
};

// Called after every Newton iteration with the iteration count and the residual: the status to
// stop with (stalled, time_limit), or nothing to go on.
using NewtonMonitor = std::function<std::optional<SolveStatus>(int iteration, double residual)>;

class NewtonLoop {
 public:
  // PROBLEM must outlive the loop. MAKE_SOLVER makes the linear solver of each Hessian pattern;
  // by default SparseCholeskySolver(options.split_factorization_min_flops).
  NewtonLoop(const NewtonProblem& problem, const NewtonOptions& options = {},
             LinearSolverFactory make_solver = {});

  // Minimises from INITIAL. The result is positions() whatever the status.
  SolveSummary solve(const Eigen::VectorXd& initial);
  const Eigen::VectorXd& positions() const { return m_y; }
  // What positions() returns before the first solve.
  void set_positions(const Eigen::VectorXd& y) { m_y = y; }
  const Eigen::VectorXd& gradient() const { return m_g; }
  const SolveSummary& summary() const { return m_summary; }
  const NewtonOptions& options() const { return m_options; }
  // A change of low_rank_tendons takes effect (a new symbolic analysis) at the next solve().
  void set_options(const NewtonOptions& options);
  // The pattern factorised: K's (with low-rank terms split off) or the full Hessian's.
  bool factorizes_low_rank() const { return m_low_rank; }
  const LinearSolver& linear_solver() const { return m_solver->k_solver(); }
  // Watches every later solve() (empty: none).
  void set_monitor(NewtonMonitor monitor) { m_monitor = std::move(monitor); }

  // H^-1 RHS (n by k) with H the exact Hessian at the last converged solve: CG with the lagged
  // factor to 1e-12, or a factorisation of H (which also proves H positive definite). Throws
  // ComputationError if the last solve did not converge or H is not positive definite.
  Eigen::MatrixXd solve_at_solution(const Eigen::MatrixXd& rhs);
  // H_k^-1 RHS with the factor of the last Newton iteration (of a Hessian near the solution,
  // perhaps PSD-projected or shifted): for predictors, not sensitivities. Empty if there is none.
  Eigen::MatrixXd solve_with_last_factor(const Eigen::MatrixXd& rhs) const;

 private:
  enum class FactorState { none, lagged, exact_at_solution };
  // Analyses K's pattern (LOW_RANK) or H's with a new linear solver.
  void analyse(bool low_rank);
  // The problem's prepare() at Y + alpha STEP, alpha = 1, 1/2, 1/4 (the line search's first
  // trials); true, with the new pattern analysed, if that widened the pattern.
  bool widen_pattern_along(const Eigen::VectorXd& step);
  bool wants_low_rank() const {
    return m_options.low_rank_tendons && m_problem.has_low_rank_terms();
  }
  double load_scale(const Eigen::VectorXd& y) const;
  // m_h and m_v = U D^1/2 at m_y (PSD-projected on request).
  void assemble_hessian(bool project_psd);
  bool factorise(const Eigen::SparseMatrix<double>& k_lower);
  // Factorises m_h at m_y (with the PSD fallbacks; EXACT: none was needed, else m_h.k keeps the
  // exact values and the factor is of the projected or shifted matrix); false if all fail.
  bool factorise_newton_hessian(SolveSummary& s, bool& exact);
  // The Newton step at m_y with gradient m_g: lagged CG, else a factorisation; false if every
  // factorisation failed.
  bool newton_step(double forcing, bool try_lagged, SolveSummary& s, bool& lagged,
                   Eigen::VectorXd& step);
  // Backtracking (Armijo) along STEP from m_y; on success m_y, m_g and ENERGY move there.
  bool line_search(const Eigen::VectorXd& step, double& energy, double& energy_magnitude);
  // Solves H x = RHS (H = m_h) to RELATIVE_TOLERANCE by CG preconditioned with the current
  // (lagged) factor within BUDGET iterations (counted into ITERATIONS); false if the budget runs
  // out or the curvature is not positive.
  bool preconditioned_cg(const Eigen::VectorXd& rhs, double relative_tolerance, int budget,
                         Eigen::VectorXd& x, int& iterations) const;
  void factorise_at_solution();

  const NewtonProblem& m_problem;
  NewtonOptions m_options;
  LinearSolverFactory m_make_solver;
  NewtonMonitor m_monitor;
  std::unique_ptr<LowRankUpdateSolver> m_solver;
  LowRankHessian m_h;            // k: the lower triangle on the analysed pattern
  Eigen::MatrixXd m_v;           // U D^1/2 of m_h
  std::vector<int> m_diagonal;   // position of each diagonal entry in m_h.k's values, or -1
  bool m_low_rank = false;       // m_h.k is K on hessian_pattern(true)
  int m_pattern_version = 0;     // the problem's pattern_version() at the last analysis
  bool m_h_at_solution = false;  // m_h is the exact Hessian at m_y
  FactorState m_factor = FactorState::none;
  int m_pcg_budget = 0;  // CG iterations worth about one factorisation
  Eigen::VectorXd m_y, m_g;
  SolveSummary m_summary;
};

}  // namespace softdrone
