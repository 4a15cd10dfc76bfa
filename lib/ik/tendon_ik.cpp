#include "ik/tendon_ik.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace softdrone::ik {

std::vector<std::string> ik_method_names() {
  return {"ipopt",       "nlopt",  "nlopt-lbfgs",     "nlopt-mma",
          "nlopt-slsqp", "thesis", "gradient-descent"};
}

optim::Method ik_method_from_string(const std::string& name) {
  if (name == "nlopt") return optim::Method::nlopt_lbfgs;
  for (const auto& allowed : ik_method_names()) {
    if (name == allowed) return optim::method_from_string(name);
  }
  std::string list;
  for (const auto& n : ik_method_names()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown IK method '" + name + "' (allowed: " + list + ")");
}

double ik_objective(FingertipModel& model, const IkProblem& problem, const Eigen::VectorXd& l,
                    Eigen::VectorXd* gradient) {
  if (!model.solve(l, problem.base)) return std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd dc_dtips;
  const double c = fingertip_objective(problem.objective, model.fingertips(), problem.target,
                                       gradient ? &dc_dtips : nullptr);
  if (gradient) *gradient = model.adjoint_gradient(dc_dtips);  // dC/dl = (dY/dl)^T dC/dY
  return c;
}

std::string IkResult::brief_report() const {
  return "IK " + status + ": " + summary.brief_report() + ", " + std::to_string(solves) +
         " equilibrium solves";
}

IkResult solve_tendon_ik(FingertipModel& model, const IkProblem& problem,
                         const IkOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const int n = model.num_rest_lengths();
  if (problem.initial_rest_lengths.size() != n || problem.lower.size() != n ||
      problem.upper.size() != n) {
    throw std::invalid_argument("tendon IK: the model has " + std::to_string(n) +
                                " rest lengths; initial, lower and upper must match");
  }
  if ((problem.lower.array() > problem.upper.array()).any()) {
    throw std::invalid_argument("tendon IK: lower rest-length bound exceeds upper");
  }
  const int solves_before = model.equilibrium_solves();
  IkResult result;

  optim::Problem p;
  p.x0 = problem.initial_rest_lengths.cwiseMax(problem.lower).cwiseMin(problem.upper);
  p.lower = problem.lower;
  p.upper = problem.upper;
  Eigen::VectorXd last_solved;
  p.objective = [&](const Eigen::VectorXd& l, Eigen::VectorXd* g) {
    last_solved = l;
    return ik_objective(model, problem, l, g);
  };

  // The objective's scale, for a tolerance that means the same for every objective and target.
  double scale_length = 0.01;
  if (model.solve(p.x0, problem.base)) {
    last_solved = p.x0;
    const Eigen::MatrixXd tips = model.fingertips();
    for (Eigen::Index i = 0; i < tips.rows(); ++i) {
      scale_length = std::max(scale_length, (tips.row(i).transpose() - problem.target).norm());
    }
  }
  const double scale = problem.objective == IkObjective::approach_c2 ? std::pow(scale_length, 4)
                                                                     : std::pow(scale_length, 2);
  optim::Options o;
  o.method = options.method;
  o.gradient_tolerance = options.gradient_tolerance * scale;
  o.max_iterations = options.max_iterations;
  o.time_limit_s = options.time_limit_s;
  o.gradient_descent.learning_rate = std::isnan(options.learning_rate)
                                         ? (is_approach(problem.objective) ? 2.5 : 0.25)
                                         : options.learning_rate;
  o.gradient_descent.min_step_norm = options.min_step_m;
  o.gradient_descent.max_step_norm = options.max_step_m;
  o.gradient_descent.armijo_alpha = 0.5;
  o.gradient_descent.armijo_beta = 0.1;

  result.summary = optim::minimize(p, o);
  result.status = optim::to_string(result.summary.status);
  result.rest_lengths = result.summary.x;
  result.objective = result.summary.objective;
  result.initial_objective = result.summary.initial_objective;
  result.kkt_error = result.summary.kkt_error;
  result.iterations = result.summary.iterations;
  // Report the fingertips of l* itself (the model may have last solved a rejected trial).
  bool ok = last_solved.size() == n && last_solved == result.rest_lengths;
  if (!ok) ok = model.solve(result.rest_lengths, problem.base);
  if (ok) {
    result.fingertips = model.fingertips();
  } else {
    result.status = "equilibrium_failed";
    result.summary.message += (result.summary.message.empty() ? "" : "; ") + model.last_error();
  }
  result.solves = model.equilibrium_solves() - solves_before;
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace softdrone::ik
