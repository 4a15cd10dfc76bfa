#include "softdrone/fem/newton_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "softdrone/fem/sparse_cholesky_solver.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

// Times per solve the contact candidates are gathered again after a failed line search.
constexpr int kCandidateRefreshes = 3;

// Forcing term of the inexact Newton step: eta = min(0.1, sqrt(residual)) (Eisenstat & Walker),
// safeguarded against oversolving the last step, eta >= 0.5 tolerance / residual, and capped at
// 0.1 (Kelley, Iterative Methods for Linear and Nonlinear Equations, 1995, eq. 6.20): a step
// that reduces the linear residual by eta leaves about eta * residual < tolerance.
double forcing_term(double residual, double tolerance) {
  return std::min(0.1, std::max(std::sqrt(residual), 0.5 * tolerance / residual));
}

// A CG iteration costs two triangular solves (4 nnz(L) flops) and a product with H (4 nnz(H)
// flops), at a rate r times lower than the factorisation's: the budget is the number of
// iterations that cost about one factorisation. r grows with the supernodes' size, i.e. with the
// flops per factor nonzero: measured 2.3 for a 1230-node box (130 flops per nonzero), 7 for an
// 8019-node box (460): r = fl / (60 nnz(L)) within [2, 8]. A deterministic model, not a
// timing: the iteration must not depend on the machine's load.
int cg_budget(const FactorCost& cost, double matrix_nonzeros) {
  const double iteration_flops = 4.0 * cost.nonzeros + 4.0 * matrix_nonzeros;
  const double rate_ratio = std::clamp(cost.flops / (60.0 * cost.nonzeros), 2.0, 8.0);
  return static_cast<int>(std::clamp(cost.flops / (rate_ratio * iteration_flops), 3.0, 30.0));
}

// Position of each column's diagonal entry in the values of the lower triangle LOWER, or -1.
std::vector<int> diagonal_positions(const Eigen::SparseMatrix<double>& lower) {
  std::vector<int> d(static_cast<std::size_t>(lower.cols()), -1);
  for (Eigen::Index c = 0; c < lower.outerSize(); ++c)
    for (int k = lower.outerIndexPtr()[c]; k < lower.outerIndexPtr()[c + 1]; ++k)
      if (lower.innerIndexPtr()[k] == c) d[static_cast<std::size_t>(c)] = k;
  return d;
}

// OPTIONS, or InputError naming the bad option.
const NewtonOptions& validated(const NewtonOptions& options) {
  std::string error;
  if (!options.is_valid(&error)) throw InputError("solver: " + error);
  return options;
}

}  // namespace

bool NewtonOptions::is_valid(std::string* error) const {
  auto fail = [&](const char* message) {
    if (error) *error = message;
    return false;
  };
  if (!(tolerance > 0.0)) return fail("tolerance must be in (0, inf)");
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (max_line_search_steps < 1) return fail("max_line_search_steps must be >= 1");
  if (!(armijo > 0.0 && armijo < 1.0)) return fail("armijo must be in (0, 1)");
  if (!(force_floor >= 0.0 && std::isfinite(force_floor)))
    return fail("force_floor_N must be in [0, inf)");
  if (!(split_factorization_min_flops >= 0.0))
    return fail("split_factorization_min_flops must be in [0, inf]");
  if (!(time_limit_s > 0.0)) return fail("time_limit_s must be in (0, inf]");
  return true;
}

const char* to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::converged:
      return "converged";
    case SolveStatus::max_iterations:
      return "max_iterations";
    case SolveStatus::line_search_failed:
      return "line_search_failed";
    case SolveStatus::factorization_failed:
      return "factorization_failed";
    case SolveStatus::inverted_input:
      return "inverted_input";
    case SolveStatus::stalled:
      return "stalled";
    case SolveStatus::time_limit:
      return "time_limit";
    case SolveStatus::cancelled:
      return "cancelled";
  }
  return "unknown";
}

std::string SolveSummary::report() const {
  std::ostringstream s;
  s << to_string(status) << " after " << iterations << " Newton iterations ("
    << projected_iterations << " projected, " << factorizations << " factorisations, "
    << pcg_iterations << " CG), residual " << residual << " of load scale " << load_scale << " N, "
    << solve_seconds << " s";
  if (continued())
    s << ", continued in " << continuation_steps << " steps (" << rejected_steps << " retried)";
  return s.str();
}

NewtonLoop::NewtonLoop(const NewtonProblem& problem, const NewtonOptions& options,
                       LinearSolverFactory make_solver)
    : m_problem(problem), m_options(validated(options)), m_make_solver(std::move(make_solver)) {
  analyse(wants_low_rank());
}

void NewtonLoop::set_options(const NewtonOptions& options) {
  m_options = validated(options);
}

void NewtonLoop::analyse(bool low_rank) {
  m_low_rank = low_rank;
  m_pattern_version = m_problem.pattern_version();
  m_factor = FactorState::none;
  m_h_at_solution = false;
  m_h.k = m_problem.hessian_pattern(low_rank);
  m_h.u.resize(m_h.k.rows(), 0);
  m_h.d.resize(0);
  m_v.resize(m_h.k.rows(), 0);
  m_diagonal = diagonal_positions(m_h.k);
  std::unique_ptr<LinearSolver> solver =
      m_make_solver
          ? m_make_solver()
          : std::make_unique<SparseCholeskySolver>(m_options.split_factorization_min_flops);
  solver->analyse(m_h.k);  // symbolic analysis once per pattern
  m_pcg_budget = cg_budget(solver->cost(), static_cast<double>(m_h.k.nonZeros()));
  m_solver = std::make_unique<LowRankUpdateSolver>(std::move(solver));
}

double NewtonLoop::load_scale(const Eigen::VectorXd& y) const {
  const double scale = std::max(m_problem.load_scale(y), m_options.force_floor);
  return scale > 1e-12 * m_problem.reference_force() ? scale : m_problem.reference_force();
}

void NewtonLoop::assemble_hessian(bool project_psd) {
  m_problem.hessian(m_y, project_psd, m_low_rank, m_h);
  m_v = m_h.u * m_h.d.cwiseSqrt().asDiagonal();  // sigma' > 0: V = U D^1/2
}

bool NewtonLoop::factorise(const Eigen::SparseMatrix<double>& k_lower) {
  const bool ok = m_solver->factorise(k_lower, m_v);
  m_factor = ok ? FactorState::lagged : FactorState::none;
  return ok;
}

bool NewtonLoop::factorise_newton_hessian(SolveSummary& s, bool& exact) {
  exact = true;
  ++s.factorizations;
  if (factorise(m_h.k)) return true;
  // Not positive definite: project every element Hessian onto PSD matrices. (With the low-rank
  // split K may be indefinite where H is not; the projected K + U D U^T is SPD either way, so
  // the step stays a descent direction.) m_h.k gets H's exact values back afterwards, for CG.
  exact = false;
  ++s.projected_iterations;
  const std::vector<double> values(m_h.k.valuePtr(), m_h.k.valuePtr() + m_h.k.nonZeros());
  auto restore = [&] {
    std::copy(values.begin(), values.end(), m_h.k.valuePtr());
    return true;
  };
  assemble_hessian(true);
  ++s.factorizations;
  if (factorise(m_h.k)) return restore();
  // Still singular (a node held by nothing but PSD-projected tets): shift the diagonal.
  double shift = 1e-10 * m_h.k.diagonal().cwiseAbs().maxCoeff();
  for (int k = 0; k < 12; ++k, shift *= 10.0) {
    Eigen::SparseMatrix<double> shifted = m_h.k;
    for (const int d : m_diagonal)
      if (d >= 0) shifted.valuePtr()[d] += shift;
    ++s.factorizations;
    if (factorise(shifted)) return restore();
  }
  restore();
  return false;
}

bool NewtonLoop::preconditioned_cg(const Eigen::VectorXd& rhs, double relative_tolerance,
                                   int budget, Eigen::VectorXd& x, int& iterations) const {
  // Preconditioned CG on H x = rhs from x = 0 (Nocedal & Wright, Alg. 5.3), M = the lagged
  // factor (K_f + V_f V_f^T), H = K + V V^T.
  const auto k = m_h.k.selfadjointView<Eigen::Lower>();
  x.setZero(rhs.size());
  const double target = relative_tolerance * rhs.norm();
  if (!(target > 0.0)) return true;  // rhs = 0: x = 0
  Eigen::VectorXd r = rhs;
  Eigen::VectorXd z = m_solver->solve(r);
  Eigen::VectorXd d = z, hd;
  double rz = r.dot(z);
  for (int i = 0; i < budget; ++i) {
    ++iterations;
    hd.noalias() = k * d;
    if (m_v.cols() > 0) hd.noalias() += m_v * (m_v.transpose() * d);
    const double curvature = d.dot(hd);
    if (!(curvature > 0.0)) return false;  // indefinite Hessian: factorise (and project)
    const double alpha = rz / curvature;
    x += alpha * d;
    r -= alpha * hd;
    if (r.norm() <= target) return x.allFinite();
    z = m_solver->solve(r);
    const double rz_next = r.dot(z);
    d = z + (rz_next / rz) * d;
    rz = rz_next;
  }
  return false;
}

bool NewtonLoop::newton_step(double forcing, bool try_lagged, SolveSummary& s, bool& lagged,
                             Eigen::VectorXd& step) {
  lagged = try_lagged && preconditioned_cg(-m_g, forcing, m_pcg_budget, step, s.pcg_iterations);
  if (lagged) return true;
  bool exact = true;
  if (!factorise_newton_hessian(s, exact)) return false;
  // K indefinite does not make H so: with the split, the exact H's step by CG preconditioned
  // with the projected factor first (positive curvature throughout: a descent direction).
  if (exact || !m_low_rank ||
      !preconditioned_cg(-m_g, forcing, m_pcg_budget, step, s.pcg_iterations))
    step = m_solver->solve(-m_g);
  return true;
}

bool NewtonLoop::line_search(const Eigen::VectorXd& step, double& energy,
                             double& energy_magnitude) {
  // Backtracking (Armijo); near the solution energy differences drown in round-off, so a step
  // that does not raise the energy beyond round-off and reduces the force is accepted.
  const double slope = m_g.dot(step);
  Eigen::VectorXd trial, trial_g;
  double alpha = std::min(1.0, m_problem.max_step_fraction(m_y, step));
  if (!(alpha > 0.0)) return false;
  for (int k = 0; k < m_options.max_line_search_steps; ++k, alpha *= 0.5) {
    trial = m_y + alpha * step;
    const double trial_energy = m_problem.energy(trial);
    if (!std::isfinite(trial_energy)) continue;  // inadmissible or non-finite energy
    if (trial_energy <= energy + m_options.armijo * alpha * slope) {
      m_y = trial;
      energy = m_problem.gradient(m_y, m_g);
      energy_magnitude = m_problem.last_energy_magnitude();
      return true;
    }
    // Energies are sums of many terms: differences below ~1e-13 of their magnitude are noise.
    const double roundoff =
        std::max(1e-13 * std::max(m_problem.last_energy_magnitude(), energy_magnitude),
                 m_problem.energy_noise());
    if (trial_energy <= energy + roundoff) {
      m_problem.gradient(trial, trial_g);
      if (trial_g.norm() < m_g.norm()) {  // evaluated at this very point: keep it
        m_y = trial;
        m_g.swap(trial_g);
        energy = trial_energy;
        energy_magnitude = m_problem.last_energy_magnitude();
        return true;
      }
    }
  }
  return false;
}

SolveSummary NewtonLoop::solve(const Eigen::VectorXd& initial) {
  const auto start = std::chrono::steady_clock::now();
  m_problem.prepare(initial);
  if (wants_low_rank() != m_low_rank || m_problem.pattern_version() != m_pattern_version)
    analyse(wants_low_rank());
  if (m_factor == FactorState::exact_at_solution) m_factor = FactorState::lagged;
  m_h_at_solution = false;
  SolveSummary s;
  auto finish = [&](SolveStatus status) {
    s.status = status;
    s.solve_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    m_summary = s;
    return s;
  };
  if (initial.size() != m_problem.num_dofs())
    throw InputError("initial positions: expected " + std::to_string(m_problem.num_dofs()) +
                     " coordinates, got " + std::to_string(initial.size()));
  m_y = initial;
  // The gradient first: a warm start that already meets the tolerance costs no Hessian.
  double energy = m_problem.gradient(m_y, m_g);
  double energy_magnitude = m_problem.last_energy_magnitude();
  if (!std::isfinite(energy) || !m_problem.admissible(m_y)) {
    s.residual = std::numeric_limits<double>::infinity();
    return finish(SolveStatus::inverted_input);
  }
  Eigen::VectorXd step;
  bool last_step_lagged = false;
  double last_residual = 0.0;
  int refreshes = 0;
  for (;;) {
    s.load_scale = load_scale(m_y);
    s.residual = m_g.norm() / s.load_scale;
    if (s.residual <= m_options.tolerance) return finish(SolveStatus::converged);
    if (m_options.cancel && m_options.cancel()) return finish(SolveStatus::cancelled);
    if (s.iterations > 0 && m_monitor)
      if (const std::optional<SolveStatus> stop = m_monitor(s.iterations, s.residual))
        return finish(*stop);
    if (s.iterations >= m_options.max_iterations) return finish(SolveStatus::max_iterations);
    ++s.iterations;
    assemble_hessian(false);
    // A lagged step that did not at least halve the residual (round-off floor near the
    // solution, or a factor too far from the current Hessian) is not tried again: the next
    // iteration factorises.
    const bool try_lagged = m_options.reuse_factorization && m_factor != FactorState::none &&
                            !(last_step_lagged && s.residual > 0.5 * last_residual);
    last_residual = s.residual;
    if (!newton_step(forcing_term(s.residual, m_options.tolerance), try_lagged, s, last_step_lagged,
                     step))
      return finish(SolveStatus::factorization_failed);
    if (!step.allFinite() || !(m_g.dot(step) < 0.0)) return finish(SolveStatus::line_search_failed);
    if (!line_search(step, energy, energy_magnitude)) {
      // Contact candidates were gathered near the solve's start: a step that slides a node past
      // them meets only inadmissible trial states (a node inside a body it has no pair with).
      // Gathered again along the step, new pairs make the iteration worth repeating.
      if (refreshes >= kCandidateRefreshes || !widen_pattern_along(step))
        return finish(SolveStatus::line_search_failed);
      ++refreshes;
      energy = m_problem.gradient(m_y, m_g);  // a new pair may be active here already
      energy_magnitude = m_problem.last_energy_magnitude();
    }
  }
}

bool NewtonLoop::widen_pattern_along(const Eigen::VectorXd& step) {
  const int version = m_problem.pattern_version();
  for (double alpha : {1.0, 0.5, 0.25}) m_problem.prepare(m_y + alpha * step);
  if (m_problem.pattern_version() == version) return false;
  analyse(wants_low_rank());
  return true;
}

Eigen::MatrixXd NewtonLoop::solve_at_solution(const Eigen::MatrixXd& rhs) {
  if (!m_summary.converged())
    throw ComputationError(std::string("sensitivities need a converged equilibrium; the last solve "
                                       "ended with status ") +
                           to_string(m_summary.status));
  if (m_factor == FactorState::lagged && m_options.reuse_factorization) {
    // CG with the lagged factor (of the last Newton iterate, a few um away) to 1e-12: the exact
    // linear sensitivity without a factorisation. Fallback: factorise the exact Hessian.
    if (!m_h_at_solution) assemble_hessian(false);
    m_h_at_solution = true;
    Eigen::MatrixXd x(rhs.rows(), rhs.cols());
    Eigen::VectorXd column;
    int iterations = 0;
    bool ok = true;
    for (Eigen::Index c = 0; ok && c < rhs.cols(); ++c) {
      ok = preconditioned_cg(rhs.col(c), 1e-12, 3 * m_pcg_budget, column, iterations);
      if (ok) x.col(c) = column;
    }
    if (ok) return x;
  }
  factorise_at_solution();
  return m_solver->solve(rhs);
}

Eigen::MatrixXd NewtonLoop::solve_with_last_factor(const Eigen::MatrixXd& rhs) const {
  if (m_factor == FactorState::none || !m_solver) return {};
  return m_solver->solve(rhs);
}

void NewtonLoop::factorise_at_solution() {
  if (m_factor == FactorState::exact_at_solution) return;
  if (!m_h_at_solution) assemble_hessian(false);
  m_h_at_solution = true;
  bool ok = factorise(m_h.k);
  if (!ok && m_low_rank) {
    // K = H - U D U^T may be indefinite where H is positive definite: factorise H itself on the
    // full pattern (the next solve() returns to the low-rank pattern).
    analyse(false);
    assemble_hessian(false);
    m_h_at_solution = true;
    ok = factorise(m_h.k);
  }
  if (!ok)
    throw ComputationError(
        "the Hessian at the equilibrium is not positive definite: dY/dl is "
        "undefined there");
  m_factor = FactorState::exact_at_solution;
}

}  // namespace softdrone
