#include "softdrone/optim/optimizer.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>

#include "softdrone/io/input_error.hpp"
#include "softdrone/optim/evaluator.hpp"

namespace softdrone::optim {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

struct MethodInfo {
  Method method;
  const char* name;
  bool gradient;
  bool inequality;
  bool equality;
};

constexpr MethodInfo method_table[] = {
    {Method::ipopt, "ipopt", true, true, true},
    {Method::nlopt_lbfgs, "nlopt-lbfgs", true, false, false},
    {Method::nlopt_mma, "nlopt-mma", true, true, false},
    {Method::nlopt_slsqp, "nlopt-slsqp", true, true, true},
    {Method::nlopt_bobyqa, "nlopt-bobyqa", false, false, false},
    {Method::nlopt_cobyla, "nlopt-cobyla", false, true, true},
    {Method::gradient_descent, "gradient-descent", true, false, false},
};

const MethodInfo& info(Method method) {
  for (const auto& m : method_table) {
    if (m.method == method) return m;
  }
  throw std::logic_error("optim: unknown method");
}

// %.Ng of VALUE.
std::string general(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}
std::string scientific(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.2e", value);
  return buffer;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
bool Problem::has_bounds() const {
  return (lower.size() > 0 && lower.array().isFinite().any()) ||
         (upper.size() > 0 && upper.array().isFinite().any());
}

bool Problem::is_valid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  const auto n = x0.size();
  if (n == 0) return fail("the problem has no variables (x0 is empty)");
  if (!x0.allFinite()) return fail("x0 is not finite");
  if (lower.size() != 0 && lower.size() != n) return fail("lower bounds size differs from x0");
  if (upper.size() != 0 && upper.size() != n) return fail("upper bounds size differs from x0");
  if (!objective) return fail("no objective");
  if (lower.size() != 0 && upper.size() != 0) {
    for (Eigen::Index i = 0; i < n; ++i) {
      if (std::isnan(lower[i]) || std::isnan(upper[i]) || lower[i] > upper[i]) {
        return fail("bounds of variable " + std::to_string(i) + " are empty or NaN");
      }
    }
  }
  if (num_inequality < 0 || num_equality < 0) return fail("negative constraint count");
  if (num_inequality > 0 && !inequality) return fail("inequality count without a callback");
  if (num_equality > 0 && !equality) return fail("equality count without a callback");
  return true;
}

bool Options::is_valid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (!(gradient_tolerance >= 0.0)) return fail("gradient_tolerance must be >= 0");
  if (!(function_tolerance >= 0.0)) return fail("function_tolerance must be >= 0");
  if (!(parameter_tolerance >= 0.0)) return fail("parameter_tolerance must be >= 0");
  if (!(constraint_tolerance >= 0.0)) return fail("constraint_tolerance must be >= 0");
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (max_function_evaluations < 0) return fail("max_function_evaluations must be >= 0");
  if (!(time_limit_s > 0.0)) return fail("time_limit_s must be > 0");
  const auto& gd = gradient_descent;
  if (!(gd.learning_rate > 0.0) || !std::isfinite(gd.learning_rate)) {
    return fail("gradient_descent.learning_rate must be in (0, inf)");
  }
  if (!(gd.armijo_alpha > 0.0 && gd.armijo_alpha < 1.0)) {
    return fail("gradient_descent.armijo_alpha must be in (0, 1)");
  }
  if (!(gd.armijo_beta > 0.0 && gd.armijo_beta < 1.0)) {
    return fail("gradient_descent.armijo_beta must be in (0, 1)");
  }
  if (!(gd.min_step_norm >= 0.0) || !(gd.max_step_norm >= gd.min_step_norm)) {
    return fail("gradient_descent step norms must satisfy 0 <= min_step_norm <= max_step_norm");
  }
  if (gd.max_backtracks < 1) return fail("gradient_descent.max_backtracks must be >= 1");
  return true;
}

// ---------------------------------------------------------------------------------------------
std::string to_string(Method method) {
  return info(method).name;
}

std::vector<std::string> method_names() {
  std::vector<std::string> names;
  for (const auto& m : method_table) names.emplace_back(m.name);
  names.emplace_back("thesis");
  return names;
}

Method method_from_string(const std::string& name, const std::string& field) {
  if (name == "thesis") return Method::gradient_descent;
  for (const auto& m : method_table) {
    if (name == m.name) return m.method;
  }
  throw unknown_name_error(field, "optimization method", name, method_names());
}

bool method_uses_gradient(Method method) {
  return info(method).gradient;
}
bool method_supports_inequality(Method method) {
  return info(method).inequality;
}
bool method_supports_equality(Method method) {
  return info(method).equality;
}

std::string to_string(Status status) {
  switch (status) {
    case Status::converged:
      return "converged";
    case Status::function_tolerance:
      return "function_tolerance";
    case Status::parameter_tolerance:
      return "parameter_tolerance";
    case Status::max_iterations:
      return "max_iterations";
    case Status::max_function_evaluations:
      return "max_function_evaluations";
    case Status::time_limit:
      return "time_limit";
    case Status::line_search_failed:
      return "line_search_failed";
    case Status::infeasible:
      return "infeasible";
    case Status::failed:
      return "failed";
    case Status::invalid_input:
      return "invalid_input";
  }
  return "failed";
}

bool Summary::converged() const {
  return status == Status::converged || status == Status::function_tolerance ||
         status == Status::parameter_tolerance;
}

std::string Summary::brief_report() const {
  std::string s = to_string(method) + ": " + to_string(status) + ", f = " + general(objective, 6) +
                  " (from " + general(initial_objective, 6) + "), " + std::to_string(iterations) +
                  " iterations, " + std::to_string(function_evaluations) + " evaluations, " +
                  general(time_s, 3) + " s";
  if (!std::isnan(kkt_error)) s += ", KKT " + scientific(kkt_error);
  if (constraint_violation > 0.0) s += ", violation " + scientific(constraint_violation);
  if (!message.empty()) s += " (" + message + ")";
  return s;
}

// ---------------------------------------------------------------------------------------------
namespace detail {

Eigen::VectorXd lower_or_inf(const Problem& problem) {
  return problem.lower.size() ? problem.lower
                              : Eigen::VectorXd::Constant(problem.dimension(), -inf);
}
Eigen::VectorXd upper_or_inf(const Problem& problem) {
  return problem.upper.size() ? problem.upper : Eigen::VectorXd::Constant(problem.dimension(), inf);
}

double projected_gradient_norm(const Problem& problem, const Eigen::VectorXd& x,
                               const Eigen::VectorXd& gradient) {
  const Eigen::VectorXd lo = lower_or_inf(problem), hi = upper_or_inf(problem);
  const Eigen::VectorXd stepped = (x - gradient).cwiseMax(lo).cwiseMin(hi);
  return (x - stepped).lpNorm<Eigen::Infinity>();
}

Evaluator::Evaluator(const Problem& problem, const Options& options)
    : m_problem(problem),
      m_options(options),
      m_always_gradient(method_uses_gradient(options.method)),
      m_start(std::chrono::steady_clock::now()) {}

bool Evaluator::cached(const Eigen::VectorXd& x, bool want_gradient) const {
  const bool last = m_cache_valid && x.size() == m_cache_x.size() && x == m_cache_x &&
                    (m_cache_has_gradient || !want_gradient);
  const bool best = m_has_best && x.size() == m_best_x.size() && x == m_best_x &&
                    (m_best_has_gradient || !want_gradient);
  return last || best;
}

double Evaluator::value(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) {
  const bool want_gradient = gradient != nullptr;
  if (m_cache_valid && x.size() == m_cache_x.size() && x == m_cache_x &&
      (m_cache_has_gradient || !want_gradient)) {
    if (want_gradient) *gradient = m_cache_gradient;
    return m_cache_value;
  }
  if (m_has_best && x.size() == m_best_x.size() && x == m_best_x &&
      (m_best_has_gradient || !want_gradient)) {
    if (want_gradient) *gradient = m_best_gradient;
    return m_best_value;
  }
  const bool compute_gradient = want_gradient || m_always_gradient;
  Eigen::VectorXd g;
  if (compute_gradient) g = Eigen::VectorXd::Zero(x.size());
  const double f = m_problem.objective(x, compute_gradient ? &g : nullptr);
  ++m_function_evaluations;
  if (compute_gradient) ++m_gradient_evaluations;
  m_cache_valid = true;
  m_cache_has_gradient = compute_gradient && g.allFinite();
  m_cache_x = x;
  m_cache_value = f;
  m_cache_gradient = g;
  if (std::isfinite(f) && f < m_best_value) {
    m_has_best = true;
    m_best_value = f;
    m_best_x = x;
    m_best_has_gradient = m_cache_has_gradient;
    m_best_gradient = g;
  }
  if (want_gradient) *gradient = g;
  return f;
}

void Evaluator::inequality(const Eigen::VectorXd& x, Eigen::VectorXd& values,
                           Eigen::MatrixXd* jacobian) {
  values.setZero(m_problem.num_inequality);
  if (jacobian) jacobian->setZero(m_problem.num_inequality, x.size());
  if (m_problem.num_inequality > 0) m_problem.inequality(x, values, jacobian);
}

void Evaluator::equality(const Eigen::VectorXd& x, Eigen::VectorXd& values,
                         Eigen::MatrixXd* jacobian) {
  values.setZero(m_problem.num_equality);
  if (jacobian) jacobian->setZero(m_problem.num_equality, x.size());
  if (m_problem.num_equality > 0) m_problem.equality(x, values, jacobian);
}

double Evaluator::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
}

bool Evaluator::past_deadline() const {
  return elapsed_s() > m_options.time_limit_s;
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------
Eigen::VectorXd project_onto_bounds(const Problem& problem, const Eigen::VectorXd& x) {
  return x.cwiseMax(detail::lower_or_inf(problem)).cwiseMin(detail::upper_or_inf(problem));
}

double constraint_violation(const Problem& problem, const Eigen::VectorXd& x) {
  double violation = 0.0;
  Eigen::VectorXd c;
  if (problem.num_inequality > 0) {
    c.setZero(problem.num_inequality);
    problem.inequality(x, c, nullptr);
    violation = std::max(violation, c.cwiseMax(0.0).maxCoeff());
  }
  if (problem.num_equality > 0) {
    c.setZero(problem.num_equality);
    problem.equality(x, c, nullptr);
    violation = std::max(violation, c.cwiseAbs().maxCoeff());
  }
  return violation;
}

namespace {

// KKT error from a gradient already at hand (see kkt_error()).
double kkt_error_with_gradient(const Problem& problem, const Eigen::VectorXd& x,
                               const Eigen::VectorXd& gradient, double active_tolerance) {
  const Eigen::Index n = x.size();
  const Eigen::VectorXd lo = detail::lower_or_inf(problem), hi = detail::upper_or_inf(problem);
  // Rows of the active constraints: all equalities, inequalities with g >= -tol.
  Eigen::MatrixXd rows(0, n);
  std::vector<bool> is_inequality;
  if (problem.num_equality > 0) {
    Eigen::VectorXd h = Eigen::VectorXd::Zero(problem.num_equality);
    Eigen::MatrixXd jh = Eigen::MatrixXd::Zero(problem.num_equality, n);
    problem.equality(x, h, &jh);
    rows = jh;
    is_inequality.assign(static_cast<std::size_t>(problem.num_equality), false);
  }
  if (problem.num_inequality > 0) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(problem.num_inequality);
    Eigen::MatrixXd jg = Eigen::MatrixXd::Zero(problem.num_inequality, n);
    problem.inequality(x, g, &jg);
    for (int i = 0; i < problem.num_inequality; ++i) {
      if (g[i] >= -active_tolerance) {
        rows.conservativeResize(rows.rows() + 1, Eigen::NoChange);
        rows.row(rows.rows() - 1) = jg.row(i);
        is_inequality.push_back(true);
      }
    }
  }
  // Variables strictly inside their bounds; the multipliers are fitted on these only, the
  // bound multipliers are implied by the sign test of the projection below.
  std::vector<Eigen::Index> free;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double scale = active_tolerance * (1.0 + std::abs(x[i]));
    if (x[i] > lo[i] + scale && x[i] < hi[i] - scale) free.push_back(i);
  }
  Eigen::VectorXd residual = gradient;
  std::vector<bool> kept(static_cast<std::size_t>(rows.rows()), true);
  for (Eigen::Index pass = 0; pass <= rows.rows(); ++pass) {
    std::vector<Eigen::Index> use;
    for (Eigen::Index r = 0; r < rows.rows(); ++r) {
      if (kept[static_cast<std::size_t>(r)]) use.push_back(r);
    }
    residual = gradient;
    if (use.empty() || free.empty()) break;
    Eigen::MatrixXd a(static_cast<Eigen::Index>(free.size()),
                      static_cast<Eigen::Index>(use.size()));
    Eigen::VectorXd b(static_cast<Eigen::Index>(free.size()));
    for (std::size_t i = 0; i < free.size(); ++i) {
      b[static_cast<Eigen::Index>(i)] = -gradient[free[i]];
      for (std::size_t r = 0; r < use.size(); ++r) {
        a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(r)) = rows(use[r], free[i]);
      }
    }
    const Eigen::VectorXd lambda = a.completeOrthogonalDecomposition().solve(b);
    // L = f + lambda^T c: inequality multipliers must be >= 0; drop the most negative and refit.
    Eigen::Index worst = -1;
    double worst_value = 0.0;
    for (std::size_t r = 0; r < use.size(); ++r) {
      const double l = lambda[static_cast<Eigen::Index>(r)];
      if (is_inequality[static_cast<std::size_t>(use[r])] && l < worst_value) {
        worst_value = l;
        worst = use[r];
      }
    }
    if (worst >= 0) {
      kept[static_cast<std::size_t>(worst)] = false;
      continue;
    }
    for (std::size_t r = 0; r < use.size(); ++r) {
      residual += lambda[static_cast<Eigen::Index>(r)] * rows.row(use[r]).transpose();
    }
    break;
  }
  const Eigen::VectorXd stepped = (x - residual).cwiseMax(lo).cwiseMin(hi);
  return (x - stepped).lpNorm<Eigen::Infinity>();
}

}  // namespace

double kkt_error(const Problem& problem, const Eigen::VectorXd& x, double active_tolerance) {
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(x.size());
  problem.objective(x, &gradient);
  return kkt_error_with_gradient(problem, x, gradient, active_tolerance);
}

Summary minimize(const Problem& problem, const Options& options) {
  Summary summary;
  summary.method = options.method;
  summary.x = problem.x0;
  std::string why;
  if (!problem.is_valid(&why) || !options.is_valid(&why)) {
    summary.status = Status::invalid_input;
    summary.message = why;
    return summary;
  }
  if (problem.num_inequality > 0 && !method_supports_inequality(options.method)) {
    summary.status = Status::invalid_input;
    summary.message = to_string(options.method) + " does not support inequality constraints";
    return summary;
  }
  if (problem.num_equality > 0 && !method_supports_equality(options.method)) {
    summary.status = Status::invalid_input;
    summary.message = to_string(options.method) + " does not support equality constraints";
    return summary;
  }
  detail::Evaluator evaluator(problem, options);
  const Eigen::VectorXd x0 = project_onto_bounds(problem, problem.x0);
  summary.x = x0;
  try {
    summary.initial_objective = evaluator.value(x0, nullptr);
    detail::BackendResult result;
    switch (options.method) {
      case Method::ipopt:
        result = detail::run_ipopt(evaluator, x0);
        break;
      case Method::gradient_descent:
        result = detail::run_gradient_descent(evaluator, x0);
        break;
      default:
        result = detail::run_nlopt(evaluator, x0);
        break;
    }
    summary.status = result.status;
    summary.iterations = result.iterations;
    summary.message = result.message;
    summary.x = result.x.size() == x0.size() && result.x.allFinite() ? result.x : x0;
    summary.x = project_onto_bounds(problem, summary.x);
    const bool gradient = method_uses_gradient(options.method);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(x0.size());
    summary.objective = evaluator.value(summary.x, gradient ? &g : nullptr);
    // Bounds-only problems: never return a point worse than the best one evaluated.
    if (problem.num_inequality == 0 && problem.num_equality == 0 && evaluator.has_best() &&
        (!std::isfinite(summary.objective) || evaluator.best_value() < summary.objective)) {
      summary.x = evaluator.best_x();
      summary.objective = evaluator.value(summary.x, gradient ? &g : nullptr);
    }
    if (gradient && g.allFinite() && std::isfinite(summary.objective)) {
      summary.kkt_error = kkt_error_with_gradient(problem, summary.x, g, 1e-7);
    }
    summary.constraint_violation = constraint_violation(problem, summary.x);
  } catch (const std::exception& e) {
    summary.status = Status::failed;
    summary.message = e.what();
    if (evaluator.has_best()) {
      summary.x = evaluator.best_x();
      summary.objective = evaluator.best_value();
    }
  }
  summary.function_evaluations = evaluator.function_evaluations();
  summary.gradient_evaluations = evaluator.gradient_evaluations();
  summary.time_s = evaluator.elapsed_s();
  return summary;
}

}  // namespace softdrone::optim
