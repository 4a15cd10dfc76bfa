// GCC 12 reports a false -Wnull-dereference inside Eigen's CHOLMOD wrapper (Eigen/SparseCore
// SparseRef of a compressed matrix, after inlining); the wrapper is only used here.
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include "fem/newton_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "fem/serial_openmp_scope.hpp"
#include "io/input_error.hpp"

namespace softdrone {
namespace {

// Forcing term of the inexact Newton step: eta = min(0.1, sqrt(residual)) (Eisenstat & Walker),
// safeguarded against oversolving the last step, eta >= 0.5 tolerance / residual, and capped at
// 0.1 (Kelley, Iterative Methods for Linear and Nonlinear Equations, 1995, eq. 6.20): a step
// that reduces the linear residual by eta leaves about eta * residual < tolerance.
double forcing_term(double residual, double tolerance) {
  return std::min(0.1, std::max(std::sqrt(residual), 0.5 * tolerance / residual));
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
  if (!(threaded_factorization_min_flops >= 0.0))
    return fail("threaded_factorization_min_flops must be in [0, inf]");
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
    case SolveStatus::inverted_input:
      return "inverted_input";
  }
  return "unknown";
}

std::string SolveSummary::report() const {
  std::ostringstream s;
  s << to_string(status) << " after " << iterations << " Newton iterations ("
    << projected_iterations << " projected, " << factorizations << " factorisations, "
    << pcg_iterations << " CG), residual " << residual << " of load scale " << load_scale << " N, "
    << solve_seconds << " s";
  return s.str();
}

NewtonSolver::NewtonSolver(const FemModel& model, const NewtonOptions& options)
    : m_model(model), m_options(options) {
  std::string error;
  if (!options.is_valid(&error)) throw InputError("solver: " + error);
  analyse(wants_low_rank());
  // Each elastic element energy cancels ~mu V_e (tr F^T F - 3 against 2 ln J) down to its small
  // strain energy, so the total carries an absolute round-off of ~eps mu V however small the
  // strains are; below that, energy comparisons are noise (generously: 1e-15 mu V).
  m_energy_noise =
      1e-15 * model.reference_force() * std::cbrt(std::abs(mesh_volume(model.body().mesh)));
  m_y = model.rest_positions();
}

void NewtonSolver::analyse(bool low_rank) {
  m_low_rank = low_rank;
  m_have_factor = m_factor_at_solution = m_h_at_solution = false;
  m_h.k = low_rank ? m_model.low_rank_pattern() : m_model.hessian_pattern();
  m_h.u.resize(m_h.k.rows(), 0);
  m_h.d.resize(0);
  const Eigen::SparseMatrix<double>& pattern = m_h.k;
  const int n = static_cast<int>(pattern.rows());
  m_perm = fill_reducing_ordering(pattern);
  // The lower triangle of P H P^T: entry (r, c) of H goes to (max, min) of (P^-1 r, P^-1 c).
  std::vector<int> inverse(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    inverse[static_cast<std::size_t>(m_perm[static_cast<std::size_t>(k)])] = k;
  m_hp = make_lower_gather(pattern, inverse, n);
  permute_hessian();
  m_llt.analyze_ordered(m_hp.lower, false);  // symbolic analysis once per mesh (and pattern)
  m_factor_flops = m_llt.cholmod().fl;
  m_factor_nonzeros = m_llt.cholmod().lnz;
  m_split.reset();
  if (m_factor_flops >= m_options.split_factorization_min_flops) {
    try {
      m_split = std::make_unique<SchurCholesky>(m_hp.lower);
      m_factor_flops = m_split->flops();
      m_factor_nonzeros = m_split->nonzeros();
    } catch (const ComputationError&) {
      m_split.reset();  // no usable bisection: one factor
    }
  }
  if (!m_split) m_llt.allocate_values();
  // A CG iteration costs two triangular solves (4 lnz flops) and a product with H (4 nnz
  // flops), at a rate r times lower than the supernodal factorisation's: the budget is the
  // number of iterations that cost about one factorisation. r grows with the supernodes' size,
  // i.e. with the flops per factor nonzero: measured (BENCHMARKS.md, "FEM, session 5") 2.3 for
  // the 1230-node box (130 flops per nonzero), 7 for the 8019-node box (460): r = fl / (60 lnz)
  // within [2, 8]. A deterministic model, not a timing: the iteration must not depend on the
  // machine's load.
  const double iteration_flops =
      4.0 * m_factor_nonzeros + 4.0 * static_cast<double>(m_hp.lower.nonZeros());
  const double rate_ratio = std::clamp(m_factor_flops / (60.0 * m_factor_nonzeros), 2.0, 8.0);
  m_pcg_budget =
      static_cast<int>(std::clamp(m_factor_flops / (rate_ratio * iteration_flops), 3.0, 30.0));
}

double NewtonSolver::load_scale(const Eigen::VectorXd& y) const {
  const ForceScales f = m_model.force_scales(y);
  const double scale = std::max({f.external, f.tendon, f.pin, m_options.force_floor});
  return scale > 1e-12 * m_model.reference_force() ? scale : m_model.reference_force();
}

void NewtonSolver::assemble_hessian(bool project_psd) {
  if (m_low_rank) {
    m_model.hessian(m_y, project_psd, m_h);
  } else {
    m_model.hessian(m_y, project_psd, m_h.k);
    m_h.u.resize(m_h.k.rows(), 0);
    m_h.d.resize(0);
  }
  permute_hessian();
}

void NewtonSolver::permute_hessian() {
  m_hp.gather(m_h.k);
  m_vp = to_permuted(m_h.u) * m_h.d.cwiseSqrt().asDiagonal();  // sigma' > 0: V = U D^1/2
}

Eigen::MatrixXd NewtonSolver::to_permuted(const Eigen::MatrixXd& v) const {
  Eigen::MatrixXd p(v.rows(), v.cols());
  for (Eigen::Index k = 0; k < v.rows(); ++k) p.row(k) = v.row(m_perm[static_cast<std::size_t>(k)]);
  return p;
}

Eigen::MatrixXd NewtonSolver::from_permuted(const Eigen::MatrixXd& p) const {
  Eigen::MatrixXd v(p.rows(), p.cols());
  for (Eigen::Index k = 0; k < p.rows(); ++k) v.row(m_perm[static_cast<std::size_t>(k)]) = p.row(k);
  return v;
}

bool NewtonSolver::threaded_blas() const {
  // Alone: not inside a scope (a body worker thread) nor any parallel region (a study).
  return m_options.threaded_factorization &&
         m_factor_flops >= m_options.threaded_factorization_min_flops &&
         !SerialOpenMpScope::active() && omp_get_level() == 0 && omp_get_max_threads() > 1;
}

bool NewtonSolver::factorize(const Eigen::SparseMatrix<double>& h) {
  if (m_split) {  // runs its halves in serial scopes of its own
    m_have_factor = m_split->factorize(h);
    return m_have_factor;
  }
  // CHOLMOD 3 opens a 4-thread team per supernode: always run those on this thread.
  const SerialOpenMpScope scope(threaded_blas() ? SerialOpenMpScope::Blas::threaded
                                                : SerialOpenMpScope::Blas::serial);
  m_llt.factorize(h);
  m_have_factor = m_llt.info() == Eigen::Success;
  return m_have_factor;
}

Eigen::VectorXd NewtonSolver::factor_solve(const Eigen::VectorXd& rhs) const {
  if (m_split) return m_split->solve(rhs);
  const SerialOpenMpScope serial;
  return m_llt.solve(rhs);
}

Eigen::MatrixXd NewtonSolver::factor_solve(const Eigen::MatrixXd& rhs) const {
  if (m_split) return m_split->solve(rhs);
  const SerialOpenMpScope serial;
  return m_llt.solve(rhs);
}

bool NewtonSolver::factorize_with_tendons(const Eigen::SparseMatrix<double>& kp) {
  if (!factorize(kp)) return false;
  // Woodbury: (K + V V^T)^-1 = K^-1 - W S^-1 W^T with W = K^-1 V and S = I + V^T W, which is
  // SPD when K is (else the factor is refused and the caller falls back).
  m_factor_v = m_vp;
  if (m_factor_v.cols() == 0) return true;
  m_factor_w = factor_solve(m_factor_v);
  Eigen::MatrixXd s = m_factor_v.transpose() * m_factor_w;
  s = 0.5 * (s + s.transpose()).eval();
  s.diagonal().array() += 1.0;
  m_capacitance.compute(s);
  m_have_factor = m_factor_w.allFinite() && m_capacitance.info() == Eigen::Success;
  return m_have_factor;
}

Eigen::MatrixXd NewtonSolver::solve_with_factor(const Eigen::MatrixXd& rp) const {
  Eigen::MatrixXd z = factor_solve(rp);
  if (m_factor_v.cols() > 0)
    z -= m_factor_w * m_capacitance.solve(m_factor_v.transpose() * z).eval();
  return z;
}

bool NewtonSolver::factorize_newton_hessian(SolveSummary& s, bool& exact) {
  exact = true;
  ++s.factorizations;
  if (factorize_with_tendons(m_hp.lower)) return true;
  // Not positive definite: project every element Hessian onto PSD matrices. (With the low-rank
  // split K may be indefinite where H is not; the projected K + U D U^T is SPD either way, so
  // the step stays a descent direction.) m_hp gets H's exact values back afterwards, for CG.
  exact = false;
  ++s.projected_iterations;
  const std::vector<double> values(m_hp.lower.valuePtr(),
                                   m_hp.lower.valuePtr() + m_hp.lower.nonZeros());
  auto restore = [&] {
    std::copy(values.begin(), values.end(), m_hp.lower.valuePtr());
    return true;
  };
  assemble_hessian(true);
  ++s.factorizations;
  if (factorize_with_tendons(m_hp.lower)) return restore();
  // Still singular (a node held by nothing but PSD-projected tets): shift the diagonal.
  double shift = 1e-10 * m_hp.lower.diagonal().cwiseAbs().maxCoeff();
  for (int k = 0; k < 12; ++k, shift *= 10.0) {
    Eigen::SparseMatrix<double> shifted = m_hp.lower;
    for (Eigen::Index c = 0; c < shifted.outerSize(); ++c)
      shifted.valuePtr()[shifted.outerIndexPtr()[c]] += shift;  // diagonal comes first
    ++s.factorizations;
    if (factorize_with_tendons(shifted)) return restore();
  }
  return false;
}

bool NewtonSolver::preconditioned_cg(const Eigen::VectorXd& rhs, double relative_tolerance,
                                     int budget, Eigen::VectorXd& x, int& iterations) const {
  // Preconditioned CG on H x = rhs from x = 0 (Nocedal & Wright, Alg. 5.3), M = the lagged
  // factor (K_f + V_f V_f^T), run on P H P^T = P K P^T + V V^T (P x = xp).
  const auto kp = m_hp.lower.selfadjointView<Eigen::Lower>();
  x.setZero(rhs.size());
  const double target = relative_tolerance * rhs.norm();
  if (!(target > 0.0)) return true;  // rhs = 0: x = 0
  Eigen::VectorXd r = to_permuted(rhs), xp = Eigen::VectorXd::Zero(rhs.size());
  Eigen::VectorXd z = solve_with_factor(r);
  Eigen::VectorXd d = z, hd;
  double rz = r.dot(z);
  for (int k = 0; k < budget; ++k) {
    ++iterations;
    hd.noalias() = kp * d;
    if (m_vp.cols() > 0) hd.noalias() += m_vp * (m_vp.transpose() * d);
    const double curvature = d.dot(hd);
    if (!(curvature > 0.0)) return false;  // indefinite Hessian: factorise (and project)
    const double alpha = rz / curvature;
    xp += alpha * d;
    r -= alpha * hd;
    if (r.norm() <= target) {
      x = from_permuted(xp);
      return x.allFinite();
    }
    z = solve_with_factor(r);
    const double rz_next = r.dot(z);
    d = z + (rz_next / rz) * d;
    rz = rz_next;
  }
  return false;
}

SolveSummary NewtonSolver::solve(const Eigen::VectorXd& initial) {
  const auto start = std::chrono::steady_clock::now();
  if (wants_low_rank() != m_low_rank) analyse(wants_low_rank());
  m_factor_at_solution = false;
  m_h_at_solution = false;
  SolveSummary s;
  auto finish = [&](SolveStatus status) {
    s.status = status;
    s.solve_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    m_summary = s;
    return s;
  };
  if (initial.size() != m_model.num_dofs())
    throw InputError("initial positions: expected " + std::to_string(m_model.num_dofs()) +
                     " coordinates, got " + std::to_string(initial.size()));
  m_y = initial;
  // The gradient first: a warm start that already meets the tolerance costs no Hessian.
  double energy = m_model.gradient(m_y, m_g);
  double energy_magnitude = m_model.last_energy_magnitude();
  if (!std::isfinite(energy) || !(m_model.min_volume_ratio(m_y) > 0.0)) {
    s.residual = std::numeric_limits<double>::infinity();
    return finish(SolveStatus::inverted_input);
  }
  Eigen::VectorXd step, trial, trial_g;
  bool last_step_lagged = false;
  double last_residual = 0.0;
  for (;;) {
    s.load_scale = load_scale(m_y);
    s.residual = m_g.norm() / s.load_scale;
    if (s.residual <= m_options.tolerance) return finish(SolveStatus::converged);
    if (s.iterations >= m_options.max_iterations) return finish(SolveStatus::max_iterations);
    ++s.iterations;
    assemble_hessian(false);
    // Forcing term (forcing_term): superlinear convergence of the inexact Newton iteration,
    // without oversolving the step that reaches the tolerance.
    // A lagged step that did not at least halve the residual (round-off floor near the
    // solution, or a factor too far from the current Hessian) is not tried again: the next
    // iteration factorises.
    const double forcing = forcing_term(s.residual, m_options.tolerance);
    const bool try_lagged = m_options.reuse_factorization && m_have_factor &&
                            !(last_step_lagged && s.residual > 0.5 * last_residual);
    last_residual = s.residual;
    last_step_lagged =
        try_lagged && preconditioned_cg(-m_g, forcing, m_pcg_budget, step, s.pcg_iterations);
    if (!last_step_lagged) {
      bool exact = true;
      if (!factorize_newton_hessian(s, exact)) return finish(SolveStatus::line_search_failed);
      // K indefinite does not make H so: with the split, the exact H's step by CG preconditioned
      // with the projected factor first (positive curvature throughout: a descent direction).
      if (exact || !m_low_rank ||
          !preconditioned_cg(-m_g, forcing, m_pcg_budget, step, s.pcg_iterations))
        step = from_permuted(solve_with_factor(to_permuted(-m_g)));
    }
    const double slope = m_g.dot(step);
    if (!step.allFinite() || !(slope < 0.0)) return finish(SolveStatus::line_search_failed);
    // Backtracking (Armijo); near the solution energy differences drown in round-off, so a
    // step that does not raise the energy beyond round-off and reduces the force is accepted.
    double alpha = 1.0;
    bool accepted = false;
    bool have_trial_gradient = false;  // trial_g is the gradient at the accepted trial
    double trial_energy = 0.0;
    for (int k = 0; k < m_options.max_line_search_steps; ++k, alpha *= 0.5) {
      trial = m_y + alpha * step;
      trial_energy = m_model.energy(trial);
      if (!std::isfinite(trial_energy)) continue;  // inverted element or non-finite energy
      if (trial_energy <= energy + m_options.armijo * alpha * slope) {
        accepted = true;
        break;
      }
      // Energies are sums of many terms: differences below ~1e-13 of their magnitude are noise.
      const double roundoff = std::max(
          1e-13 * std::max(m_model.last_energy_magnitude(), energy_magnitude), m_energy_noise);
      if (trial_energy <= energy + roundoff) {
        m_model.gradient(trial, trial_g);
        if (trial_g.norm() < m_g.norm()) {
          accepted = have_trial_gradient = true;
          break;
        }
      }
    }
    if (!accepted) return finish(SolveStatus::line_search_failed);
    m_y = trial;
    if (have_trial_gradient) {  // evaluated by the line search at this very point
      m_g.swap(trial_g);
      energy = trial_energy;
    } else {
      energy = m_model.gradient(m_y, m_g);
    }
    energy_magnitude = m_model.last_energy_magnitude();
  }
}

Eigen::MatrixXd NewtonSolver::solve_at_solution(const Eigen::MatrixXd& rhs) {
  if (!m_summary.converged())
    throw ComputationError(std::string("sensitivities need a converged equilibrium; the last solve "
                                       "ended with status ") +
                           to_string(m_summary.status));
  if (!m_factor_at_solution && m_options.reuse_factorization && m_have_factor) {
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
  factorize_at_solution();
  return from_permuted(solve_with_factor(to_permuted(rhs)));
}

void NewtonSolver::factorize_at_solution() {
  if (m_factor_at_solution) return;
  if (!m_h_at_solution) assemble_hessian(false);
  m_h_at_solution = true;
  bool ok = factorize_with_tendons(m_hp.lower);
  if (!ok && m_low_rank) {
    // K = H - U D U^T may be indefinite where H is positive definite: factorise H itself on the
    // full pattern (the next solve() returns to the low-rank pattern).
    analyse(false);
    assemble_hessian(false);
    m_h_at_solution = true;
    ok = factorize_with_tendons(m_hp.lower);
  }
  if (!ok)
    throw ComputationError(
        "the Hessian at the equilibrium is not positive definite: dY/dl is "
        "undefined there");
  m_factor_at_solution = true;
}

Eigen::MatrixXd NewtonSolver::actuator_jacobian() {
  const Eigen::MatrixXd b = m_model.rest_length_mixed_derivative(m_y);
  return -solve_at_solution(b);  // (6.20)
}

Eigen::VectorXd NewtonSolver::adjoint_gradient(const Eigen::VectorXd& dc_dy) {
  if (dc_dy.size() != m_model.num_dofs())
    throw InputError("dC/dY: expected " + std::to_string(m_model.num_dofs()) + " entries, got " +
                     std::to_string(dc_dy.size()));
  const Eigen::VectorXd adjoint = solve_at_solution(dc_dy);
  return -m_model.rest_length_mixed_derivative(m_y).transpose() * adjoint;
}

}  // namespace softdrone
