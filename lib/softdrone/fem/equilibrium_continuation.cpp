#include "softdrone/fem/equilibrium_continuation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"

namespace softdrone {
namespace {

using Clock = std::chrono::steady_clock;

// The statuses that end the whole solve at once, path and all.
bool gives_up(SolveStatus status) {
  return status == SolveStatus::time_limit || status == SolveStatus::cancelled;
}

// Newton budget of one continuation step: a step that needs more is too long.
constexpr int kStepIterations = 12;
// Intermediate states of the path need not be exact: relative residual of a step's solve.
constexpr double kStepTolerance = 1e-6;
// First step: this much rest-length change (m), or a quarter of the path for loads alone.
constexpr double kFirstStepLength = 0.005;
// Progress lines at most this often (s).
constexpr double kProgressInterval = 5.0;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Steps this short that fail mark a fold: the path is left by a jump of kJumpStep.
constexpr double kFoldStep = 1.0 / 128.0;
constexpr double kJumpStep = 0.05;
// Inverse iterations for the softest mode of a fold, and its amplitude (m) at the node it moves
// most.
constexpr int kModeIterations = 12;
constexpr double kModeAmplitude = 1e-3;

// Positions of the node-major vector Y mapped point by point by T.
Eigen::VectorXd transformed(const Eigen::Isometry3d& t, const Eigen::VectorXd& y) {
  Eigen::VectorXd out(y.size());
  for (Eigen::Index i = 0; i < y.size() / 3; ++i) out.segment<3>(3 * i) = t * y.segment<3>(3 * i);
  return out;
}

}  // namespace

// Newton has stopped contracting: after AFTER iterations, the residual is still above the path's
// tolerance and has not fallen by FACTOR over the last WINDOW.
struct EquilibriumContinuation::StallRule {
  std::size_t after, window;
  double factor;
  bool operator()(const std::vector<double>& residuals) const {
    const std::size_t k = residuals.size();
    return k >= after && residuals[k - 1] > kStepTolerance &&
           residuals[k - 1] > factor * residuals[k - 1 - window];
  }
};
// A direct solve or a continuation step: a converging (damped) Newton gains an order of
// magnitude within five iterations; the PSD-projected crawl of a far start gains a few percent
// per iteration.
constexpr EquilibriumContinuation::StallRule kStepStall{10, 5, 0.1};
// A jump past a fold of the path (a snap-through): the descent to the other branch may crawl
// for a while before Newton takes over.
constexpr EquilibriumContinuation::StallRule kJumpStall{30, 10, 0.5};
Eigen::VectorXd ModelLoads::slack_lengths() const {
  // A tendon is slack (zero force, (6.12)) when its rest length is at least its routed length
  // plus epsilon; 0 marks a group with no tendon on this body.
  Eigen::VectorXd slack = Eigen::VectorXd::Zero(m_model.num_groups());
  for (const Tendon& tendon : m_model.body().tendons)
    slack[tendon.group] =
        std::max(slack[tendon.group], slack_length(tendon, m_model.body().mesh.nodes));
  return slack;
}

Eigen::VectorXd ModelLoads::base_rest_positions() const {
  const Eigen::MatrixXd& x = m_model.body().mesh.nodes;
  Eigen::VectorXd y(x.size());
  for (Eigen::Index i = 0; i < x.rows(); ++i) y.segment<3>(3 * i) = x.row(i).transpose();
  return y;
}

EquilibriumContinuation::EquilibriumContinuation(LoadedProblem& problem, NewtonLoop& loop,
                                                 std::string name)
    : m_problem(problem),
      m_loop(loop),
      m_name(std::move(name)),
      m_slack_lengths(problem.slack_lengths()) {}

EquilibriumContinuation::Anchor EquilibriumContinuation::rest_anchor(
    const Eigen::VectorXd& target_lengths) const {
  Anchor a;
  a.positions = m_problem.base_rest_positions();
  a.rest_lengths = target_lengths.cwiseMax(m_slack_lengths);
  return a;  // no gravity
}

double EquilibriumContinuation::distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  double d = 0.0;
  for (Eigen::Index g = 0; g < a.size(); ++g)
    if (m_slack_lengths[g] > 0.0)
      d = std::max(
          d, std::abs(std::min(a[g], m_slack_lengths[g]) - std::min(b[g], m_slack_lengths[g])));
  return d;
}

BodyLoads EquilibriumContinuation::loads_at(const Anchor& from, const BodyLoads& to, double t) {
  const Eigen::Matrix3d r = to.base_pose.linear();
  const Eigen::Vector3d target_gravity = r.transpose() * to.effective_gravity;
  return {from.rest_lengths + t * (to.rest_lengths - from.rest_lengths), to.base_pose,
          r * (from.gravity + t * (target_gravity - from.gravity))};
}

EquilibriumContinuation::Anchor EquilibriumContinuation::anchor_of(const BodyLoads& loads,
                                                                   const Eigen::VectorXd& y) {
  Anchor a;
  a.positions = transformed(loads.base_pose.inverse(), y);
  a.rest_lengths = loads.rest_lengths;
  a.gravity = loads.base_pose.linear().transpose() * loads.effective_gravity;
  return a;
}

void EquilibriumContinuation::set_loads(const Anchor& from, const BodyLoads& to, double t) {
  set_target_loads(loads_at(from, to, t));
}

SolveSummary EquilibriumContinuation::newton(const Eigen::VectorXd& y, int max_iterations,
                                             double tolerance, const StallRule& stall,
                                             Clock::time_point deadline, SolveSummary& total) {
  NewtonOptions options = m_options;
  options.max_iterations = max_iterations;
  options.tolerance = tolerance;
  m_loop.set_options(options);
  std::vector<double> residuals;
  m_loop.set_monitor([&](int iteration, double residual) -> std::optional<SolveStatus> {
    if (Clock::now() > deadline) return SolveStatus::time_limit;
    if (seconds_since(m_last_progress) > kProgressInterval) {
      std::ostringstream line;
      line << "Newton iteration " << iteration << ", residual " << residual;
      progress(line.str());
    }
    residuals.push_back(residual);
    if (m_options.continuation && stall(residuals)) return SolveStatus::stalled;
    return std::nullopt;
  });
  const SolveSummary s = m_loop.solve(y);
  m_loop.set_monitor({});
  total.iterations += s.iterations;
  total.projected_iterations += s.projected_iterations;
  total.factorizations += s.factorizations;
  total.pcg_iterations += s.pcg_iterations;
  total.residual = s.residual;
  total.load_scale = s.load_scale;
  return s;
}

SolveStatus EquilibriumContinuation::continue_from(const Anchor& from, const BodyLoads& loads,
                                                   Clock::time_point deadline,
                                                   SolveSummary& total) {
  const double length = distance(from.rest_lengths, loads.rest_lengths);
  double h = length > 0.0 ? std::min(1.0, kFirstStepLength / length) : 0.25;
  double t = 0.0, t_previous = 0.0;
  Eigen::VectorXd y = transformed(loads.base_pose, from.positions), y_previous;
  // A path that ends short of its target leaves its furthest state to the next solve.
  const auto ended_at = [&](SolveStatus status) {
    if (t > 0.0) m_reached = anchor_of(loads_at(from, loads, t), y);
    return status;
  };
  while (t < 1.0) {
    const double t_next = t + 1.2 * h >= 1.0 ? 1.0 : t + h;
    set_loads(from, loads, t_next);
    const bool last = t_next == 1.0;
    const int budget = last ? std::max(kStepIterations, 20) : kStepIterations;
    const double tolerance =
        last ? m_options.tolerance : std::max(m_options.tolerance, kStepTolerance);
    // Secant predictor along the path; an inadmissible prediction is retried from Y itself.
    SolveSummary s;
    if (y_previous.size() > 0) {
      const Eigen::VectorXd predicted = y + ((t_next - t) / (t - t_previous)) * (y - y_previous);
      s = newton(predicted, budget, tolerance, kStepStall, deadline, total);
    }
    if (y_previous.size() == 0 || s.status == SolveStatus::inverted_input)
      s = newton(y, budget, tolerance, kStepStall, deadline, total);
    if (!s.converged() && !gives_up(s.status) && h < kFoldStep) {
      // A fold or a bifurcation (a column pulled at both sides buckles): no equilibrium near Y
      // past t, or only an unstable one. Jump ahead and let Newton descend to the branch the
      // body snaps to, from Y and, failing that, from Y pushed along its softest mode (a
      // symmetric descent never leaves a symmetric saddle); the path goes on from there.
      const double t_jump = std::min(1.0, t + kJumpStep);
      const double jump_tolerance = t_jump == 1.0 ? m_options.tolerance : tolerance;
      std::vector<Eigen::VectorXd> starts{y};
      for (int attempt = 0; attempt < 3 && !s.converged(); ++attempt) {
        if (attempt == 1) {
          const Eigen::VectorXd mode = softest_mode(from, loads, t, y, deadline, total);
          if (mode.size() == 0) break;
          starts.push_back(y + mode);
          starts.push_back(y - mode);
        }
        set_loads(from, loads, t_jump);
        s = newton(starts[static_cast<std::size_t>(attempt)], m_options.max_iterations,
                   jump_tolerance, kJumpStall, deadline, total);
        if (gives_up(s.status)) return ended_at(s.status);
      }
      if (s.converged()) {
        progress("snapped past a fold of the path at t = " + std::to_string(t));
        y_previous.resize(0);
        y = m_loop.positions();
        t = t_jump;
        ++total.continuation_steps;
        h = kFirstStepLength / std::max(length, kFirstStepLength);
        continue;
      }
    }
    if (gives_up(s.status)) return ended_at(s.status);
    if (s.converged()) {
      y_previous = std::move(y);
      y = m_loop.positions();
      t_previous = t;
      t = t_next;
      ++total.continuation_steps;
      h *= s.iterations <= 3 ? 2.0 : s.iterations <= 6 ? 1.5 : s.iterations <= 9 ? 1.0 : 0.7;
    } else {
      ++total.rejected_steps;
      if (h < kFoldStep) return ended_at(SolveStatus::stalled);  // the jump failed too
      h *= 0.35;
    }
    if (seconds_since(m_last_progress) > kProgressInterval || t == 1.0) {
      std::ostringstream line;
      line << "continuation at t = " << t << " (" << total.continuation_steps << " steps, "
           << total.rejected_steps << " retried)";
      progress(line.str());
    }
  }
  return SolveStatus::converged;
}

Eigen::VectorXd EquilibriumContinuation::softest_mode(const Anchor& from, const BodyLoads& loads,
                                                      double t, const Eigen::VectorXd& y,
                                                      Clock::time_point deadline,
                                                      SolveSummary& total) {
  // Y is an equilibrium at t: solved again (no iteration) so that the solver holds its Hessian.
  set_loads(from, loads, t);
  const SolveSummary s = newton(y, kStepIterations, std::max(m_options.tolerance, kStepTolerance),
                                kStepStall, deadline, total);
  if (!s.converged()) return {};
  // Inverse iteration v <- H^-1 v: the eigenvector of H's smallest eigenvalue, from a fixed
  // pseudo-random start (deterministic), scaled to kModeAmplitude at its largest node.
  Eigen::VectorXd v(y.size());
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    v[i] = static_cast<double>(state >> 11) * 0x1.0p-53 - 0.5;
  }
  try {
    for (int k = 0; k < kModeIterations; ++k) {
      v = m_loop.solve_at_solution(v);
      v /= v.norm();
    }
  } catch (const ComputationError&) {
    return {};
  }
  double largest = 0.0;
  for (Eigen::Index i = 0; i < v.size() / 3; ++i)
    largest = std::max(largest, v.segment<3>(3 * i).norm());
  if (!(largest > 0.0)) return {};
  return (kModeAmplitude / largest) * v;
}

void EquilibriumContinuation::progress(const std::string& what) {
  std::ostringstream line;
  line << m_name << ": " << what << ", " << seconds_since(m_start) << " s";
  log_info(line.str());
  m_last_progress = Clock::now();
}

void EquilibriumContinuation::set_target_loads(const BodyLoads& loads) {
  m_problem.set_loads(loads.base_pose, loads.effective_gravity, loads.rest_lengths);
}

SolveSummary EquilibriumContinuation::solve(const BodyLoads& loads, const Eigen::VectorXd& initial,
                                            Clock::time_point deadline) {
  m_start = m_last_progress = Clock::now();
  m_options = m_loop.options();
  SolveSummary total;
  auto finish = [&](SolveStatus status) {
    m_loop.set_options(m_options);
    total.status = status;
    total.solve_seconds = seconds_since(m_start);
    if (total.converged()) {
      m_solved = anchor_of(loads, m_loop.positions());
      m_reached = {};
    }
    return total;
  };
  set_target_loads(loads);
  const SolveSummary direct =
      newton(initial, m_options.max_iterations, m_options.tolerance, kStepStall, deadline, total);
  // A direct solve that got within the path's own tolerance is at its round-off floor: no
  // path would end any closer.
  if (direct.converged() || !m_options.continuation || gives_up(direct.status) ||
      direct.residual <= kStepTolerance)
    return finish(direct.status);
  const Eigen::VectorXd direct_end = m_loop.positions();

  // From the nearest solved state first (on a tie: the last equilibrium, then the furthest
  // state of an unfinished path, then rest), then the others in that order.
  std::vector<Anchor> anchors;
  if (m_solved.valid()) anchors.push_back(m_solved);
  if (m_reached.valid()) anchors.push_back(m_reached);
  anchors.push_back(rest_anchor(loads.rest_lengths));
  std::stable_sort(anchors.begin(), anchors.end(), [&](const Anchor& a, const Anchor& b) {
    return distance(a.rest_lengths, loads.rest_lengths) <
           distance(b.rest_lengths, loads.rest_lengths);
  });
  {
    std::ostringstream line;
    line << "direct Newton " << to_string(direct.status) << " at residual " << direct.residual
         << " after " << direct.iterations
         << " iterations; continuing in the rest lengths and loads";
    progress(line.str());
  }
  SolveStatus status = SolveStatus::stalled;
  for (const Anchor& anchor : anchors) {
    status = continue_from(anchor, loads, deadline, total);
    if (status != SolveStatus::stalled) break;
  }
  if (status == SolveStatus::stalled) {
    // Every path stalled too. Newton from a near start can contract slowly and still get there
    // (a node sliding over another finger's facets changes its contact feature from iteration
    // to iteration): the direct solve again, from where it stopped (or, if it could not start,
    // from where the last path stopped), with the jump's patience.
    const bool from_direct = direct.status == SolveStatus::stalled;
    const Eigen::VectorXd start = from_direct ? direct_end : Eigen::VectorXd(m_loop.positions());
    progress(std::string("the paths stalled; Newton again from the ") +
             (from_direct ? "direct solve's" : "last path's") + " last state");
    set_target_loads(loads);
    status =
        newton(start, m_options.max_iterations, m_options.tolerance, kJumpStall, deadline, total)
            .status;
  }
  // The model carries the target loads whatever happened; the positions are the path's last.
  if (status != SolveStatus::converged) set_target_loads(loads);
  return finish(status);
}

}  // namespace softdrone
