// The thesis' projected gradient descent with Armijo-Goldstein backtracking (Sec. 2.2.2,
// footnote 2: alpha = 0.5, beta = 0.1, step norm held between 1 and 10 cm).
#include <algorithm>
#include <cmath>
#include <optional>

#include "softdrone/optim/evaluator.hpp"

namespace softdrone::optim::detail {
namespace {

bool over_evaluations(const Evaluator& evaluator) {
  const Options& options = evaluator.options();
  return options.max_function_evaluations > 0 &&
         evaluator.function_evaluations() >= options.max_function_evaluations;
}

// Why to stop at X (gradient G) after ITERATIONS steps, before taking another; none: go on.
std::optional<Status> stop_before_step(const Evaluator& evaluator, const Eigen::VectorXd& x,
                                       const Eigen::VectorXd& g, int iterations) {
  const Options& options = evaluator.options();
  if (projected_gradient_norm(evaluator.problem(), x, g) <= options.gradient_tolerance) {
    return Status::converged;
  }
  if (iterations >= options.max_iterations) return Status::max_iterations;
  if (evaluator.past_deadline()) return Status::time_limit;
  if (over_evaluations(evaluator)) return Status::max_function_evaluations;
  return std::nullopt;
}

// Trial step -learning_rate * g with its norm clamped to [min, max].
Eigen::VectorXd trial_step(const GradientDescentOptions& gd, const Eigen::VectorXd& g) {
  Eigen::VectorXd step = -gd.learning_rate * g;
  const double norm = step.norm();
  if (norm > gd.max_step_norm) step *= gd.max_step_norm / norm;
  if (norm > 0.0 && norm < gd.min_step_norm) step *= gd.min_step_norm / norm;
  return step;
}

struct LineSearch {
  bool accepted = false;
  Eigen::VectorXd x, g;  // the last trial point and its gradient
  double f = 0.0;
  double decrease = 0.0;  // g.(x_trial - x), the last predicted decrease
};

// Backtracking: t <- alpha t until f(P(x + t s)) <= f(x) + beta g.(P(x + t s) - x).
LineSearch backtrack(Evaluator& evaluator, const Eigen::VectorXd& x, double f,
                     const Eigen::VectorXd& g, const Eigen::VectorXd& step) {
  const GradientDescentOptions& gd = evaluator.options().gradient_descent;
  LineSearch ls;
  ls.g = Eigen::VectorXd::Zero(x.size());
  ls.f = f;
  double t = 1.0;
  for (int b = 0; b < gd.max_backtracks; ++b, t *= gd.armijo_alpha) {
    ls.x = project_onto_bounds(evaluator.problem(), x + t * step);
    ls.decrease = g.dot(ls.x - x);
    if (!(ls.decrease < 0.0)) break;  // the projected step is no descent direction
    ls.f = evaluator.value(ls.x, &ls.g);
    if (std::isfinite(ls.f) && ls.g.allFinite() && ls.f <= f + gd.armijo_beta * ls.decrease) {
      ls.accepted = true;
      break;
    }
    if (over_evaluations(evaluator)) break;
  }
  return ls;
}

// The status when no trial from the point with value F was accepted.
void set_line_search_failure(BackendResult& result, const Evaluator& evaluator, double f,
                             double decrease) {
  if (over_evaluations(evaluator)) {
    result.status = Status::max_function_evaluations;
  } else if (std::abs(decrease) <= 1e-14 * std::max(std::abs(f), 1e-300)) {
    // The predicted decrease fell below the rounding of f (NLopt's ROUNDOFF_LIMITED).
    result.status = Status::function_tolerance;
    result.message = "gradient descent: roundoff limited";
  } else {
    result.status = Status::line_search_failed;
  }
}

// Why to stop after a step of length DX from the value F_OLD to X (value F, gradient G).
std::optional<Status> stop_after_step(const Evaluator& evaluator, const Eigen::VectorXd& x,
                                      const Eigen::VectorXd& g, double f_old, double f, double dx) {
  const Options& options = evaluator.options();
  const auto converged = [&] {
    return projected_gradient_norm(evaluator.problem(), x, g) <= options.gradient_tolerance;
  };
  const double df = std::abs(f_old - f);
  if (options.function_tolerance > 0.0 &&
      df <= options.function_tolerance * std::max({std::abs(f_old), std::abs(f), 1e-300})) {
    return converged() ? Status::converged : Status::function_tolerance;
  }
  if (options.parameter_tolerance > 0.0 &&
      dx <= options.parameter_tolerance * (x.norm() + options.parameter_tolerance)) {
    return converged() ? Status::converged : Status::parameter_tolerance;
  }
  return std::nullopt;
}

}  // namespace

BackendResult run_gradient_descent(Evaluator& evaluator, const Eigen::VectorXd& x0) {
  BackendResult result;
  Eigen::VectorXd x = x0;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(x.size());
  double f = evaluator.value(x, &g);
  result.x = x;
  if (!std::isfinite(f) || !g.allFinite()) {
    result.status = Status::failed;
    result.message = "objective or gradient not finite at the starting point";
    return result;
  }
  for (;;) {
    if (const auto stop = stop_before_step(evaluator, x, g, result.iterations)) {
      result.status = *stop;
      break;
    }
    const LineSearch ls =
        backtrack(evaluator, x, f, g, trial_step(evaluator.options().gradient_descent, g));
    if (!ls.accepted) {
      set_line_search_failure(result, evaluator, f, ls.decrease);
      break;
    }
    ++result.iterations;
    const double dx = (ls.x - x).norm();
    const double f_old = f;
    x = ls.x;
    g = ls.g;
    f = ls.f;
    result.x = x;
    if (const auto stop = stop_after_step(evaluator, x, g, f_old, f, dx)) {
      result.status = *stop;
      break;
    }
  }
  result.x = x;
  return result;
}

}  // namespace softdrone::optim::detail
