// The thesis' projected gradient descent with Armijo-Goldstein backtracking (Sec. 2.2.2,
// footnote 2: alpha = 0.5, beta = 0.1, step norm held between 1 and 10 cm).
#include <algorithm>
#include <cmath>

#include "softdrone/optim/evaluator.hpp"

namespace softdrone::optim::detail {

BackendResult run_gradient_descent(Evaluator& evaluator, const Eigen::VectorXd& x0) {
  const Problem& problem = evaluator.problem();
  const Options& options = evaluator.options();
  const GradientDescentOptions& gd = options.gradient_descent;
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
  auto over_evaluations = [&] {
    return options.max_function_evaluations > 0 &&
           evaluator.function_evaluations() >= options.max_function_evaluations;
  };
  for (;;) {
    if (projected_gradient_norm(problem, x, g) <= options.gradient_tolerance) {
      result.status = Status::converged;
      break;
    }
    if (result.iterations >= options.max_iterations) {
      result.status = Status::max_iterations;
      break;
    }
    if (evaluator.past_deadline()) {
      result.status = Status::time_limit;
      break;
    }
    if (over_evaluations()) {
      result.status = Status::max_function_evaluations;
      break;
    }
    // Trial step -learning_rate * g with its norm clamped to [min, max].
    Eigen::VectorXd step = -gd.learning_rate * g;
    const double norm = step.norm();
    if (norm > gd.max_step_norm) step *= gd.max_step_norm / norm;
    if (norm > 0.0 && norm < gd.min_step_norm) step *= gd.min_step_norm / norm;
    // Backtracking: t <- alpha t until f(P(x + t s)) <= f(x) + beta g.(P(x + t s) - x).
    double t = 1.0;
    bool accepted = false;
    Eigen::VectorXd x_new, g_new = Eigen::VectorXd::Zero(x.size());
    double f_new = f;
    double decrease = 0.0;
    for (int b = 0; b < gd.max_backtracks; ++b, t *= gd.armijo_alpha) {
      x_new = project_onto_bounds(problem, x + t * step);
      decrease = g.dot(x_new - x);
      if (!(decrease < 0.0)) break;  // the projected step is no descent direction
      f_new = evaluator.value(x_new, &g_new);
      if (std::isfinite(f_new) && g_new.allFinite() && f_new <= f + gd.armijo_beta * decrease) {
        accepted = true;
        break;
      }
      if (over_evaluations()) break;
    }
    if (!accepted) {
      if (over_evaluations()) {
        result.status = Status::max_function_evaluations;
      } else if (std::abs(decrease) <= 1e-14 * std::max(std::abs(f), 1e-300)) {
        // The predicted decrease fell below the rounding of f (NLopt's ROUNDOFF_LIMITED).
        result.status = Status::function_tolerance;
        result.message = "gradient descent: roundoff limited";
      } else {
        result.status = Status::line_search_failed;
      }
      break;
    }
    ++result.iterations;
    const double dx = (x_new - x).norm();
    const double df = std::abs(f - f_new);
    x = x_new;
    g = g_new;
    const double f_old = f;
    f = f_new;
    result.x = x;
    if (options.function_tolerance > 0.0 &&
        df <= options.function_tolerance * std::max({std::abs(f_old), std::abs(f), 1e-300})) {
      result.status = projected_gradient_norm(problem, x, g) <= options.gradient_tolerance
                          ? Status::converged
                          : Status::function_tolerance;
      break;
    }
    if (options.parameter_tolerance > 0.0 &&
        dx <= options.parameter_tolerance * (x.norm() + options.parameter_tolerance)) {
      result.status = projected_gradient_norm(problem, x, g) <= options.gradient_tolerance
                          ? Status::converged
                          : Status::parameter_tolerance;
      break;
    }
  }
  result.x = x;
  return result;
}

}  // namespace softdrone::optim::detail
