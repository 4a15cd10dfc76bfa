#include "softdrone/ik/tendon_ik.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "softdrone/ik/tendon_ik_detail.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone::ik {
namespace {

using detail::seconds_since;
using detail::Setup;

// IkStrategy::direct: the method on the true objective.
IkResult solve_direct(const IkOptions& options, Setup setup) {
  IkResult r;
  const Eigen::VectorXd lower = setup.problem.lower, upper = setup.problem.upper;
  if (options.method == optim::Method::gradient_descent) {
    r.summary = optim::minimize(setup.problem, setup.options);  // its own step limit
    return r;
  }
  // Ipopt and NLopt: a moving box |l - l_c|_inf <= radius, re-centred on the solution while that
  // lies on a face of the box that is not a winch-travel bound; a solve that fails (evaluations
  // without equilibrium it could not step around) is retried on a box half the size.
  const auto start = std::chrono::steady_clock::now();
  Eigen::VectorXd centre = setup.problem.x0;
  double radius = options.trust_radius_m;
  optim::Summary total;
  total.method = options.method;
  bool first = true;
  for (int round = 0;; ++round) {
    setup.problem.x0 = centre;
    setup.problem.lower = lower.cwiseMax((centre.array() - radius).matrix());
    setup.problem.upper = upper.cwiseMin((centre.array() + radius).matrix());
    setup.options.max_iterations = std::max(1, options.max_iterations - total.iterations);
    setup.options.time_limit_s = std::max(1e-3, options.time_limit_s - seconds_since(start));
    const optim::Summary s = optim::minimize(setup.problem, setup.options);
    if (first) total.initial_objective = s.initial_objective;
    first = false;
    total.iterations += s.iterations;
    total.function_evaluations += s.function_evaluations;
    total.gradient_evaluations += s.gradient_evaluations;
    const bool improved = std::isfinite(s.objective) &&
                          (!std::isfinite(total.objective) || s.objective <= total.objective);
    if (improved) {
      total.x = s.x;
      total.objective = s.objective;
    }
    total.status = s.status;
    total.message = s.message;
    const bool budget_left = round < 100 && total.iterations < options.max_iterations &&
                             seconds_since(start) <= options.time_limit_s;
    if (!s.converged()) {
      if (s.status != optim::Status::failed && s.status != optim::Status::line_search_failed) break;
      if (!budget_left || radius < options.min_trust_radius_m || total.x.size() == 0) break;
      centre = total.x;  // back off: the best point, a smaller box
      radius *= 0.5;
      continue;
    }
    // On a face of the box (not a travel bound) with the gradient pushing outwards? An interior
    // point method stops near, not on, an active bound: within 1e-3 of the radius counts.
    Eigen::VectorXd grad = Eigen::VectorXd::Zero(centre.size());
    setup.problem.objective(s.x, &grad);
    bool on_face = false;
    for (Eigen::Index i = 0; i < centre.size(); ++i) {
      const double eps = 1e-3 * radius;
      on_face = on_face || (setup.problem.lower[i] > lower[i] &&
                            s.x[i] <= setup.problem.lower[i] + eps && grad[i] > 0.0);
      on_face = on_face || (setup.problem.upper[i] < upper[i] &&
                            s.x[i] >= setup.problem.upper[i] - eps && grad[i] < 0.0);
    }
    if (!on_face) break;  // a stationary point of the travel-bounded problem
    if (!budget_left) {
      total.status = seconds_since(start) > options.time_limit_s ? optim::Status::time_limit
                                                                 : optim::Status::max_iterations;
      break;
    }
    centre = s.x;
    radius = std::min(2.0 * radius, options.max_trust_radius_m);
  }
  if (total.x.size() == 0) total.x = setup.problem.x0;
  setup.problem.lower = lower;
  setup.problem.upper = upper;
  if (std::isfinite(total.objective))
    total.kkt_error = optim::kkt_error(setup.problem, total.x, 1e-7);
  total.time_s = seconds_since(start);
  r.summary = total;
  return r;
}

// Step 1 of solve_tendon_ik: the sizes and bounds of the problem and the options are valid.
void check_inputs(const FingertipModel& model, const IkProblem& problem, const IkOptions& options) {
  const int n = model.num_rest_lengths();
  if (problem.initial_rest_lengths.size() != n || problem.lower.size() != n ||
      problem.upper.size() != n) {
    throw std::invalid_argument("tendon IK: the model has " + std::to_string(n) +
                                " rest lengths; initial, lower and upper must match");
  }
  if ((problem.lower.array() > problem.upper.array()).any()) {
    throw std::invalid_argument("tendon IK: lower rest-length bound exceeds upper");
  }
  std::string why;
  if (!options.is_valid(&why)) throw std::invalid_argument("tendon IK options: " + why);
}

// Step 2 of solve_tendon_ik: the true objective on the travel, counting FAILED_EVALUATIONS.
optim::Problem true_problem(FingertipModel& model, const IkProblem& problem,
                            int& failed_evaluations) {
  optim::Problem p;
  p.x0 = problem.initial_rest_lengths.cwiseMax(problem.lower).cwiseMin(problem.upper);
  p.lower = problem.lower;
  p.upper = problem.upper;
  p.objective = [&model, &problem, &failed_evaluations](const Eigen::VectorXd& l,
                                                        Eigen::VectorXd* g) {
    const double c = ik_objective(model, problem, l, g);
    if (!std::isfinite(c)) ++failed_evaluations;  // reported to the backend as non-finite
    return c;
  };
  return p;
}

// Step 3 of solve_tendon_ik: the equilibrium at the start X0, with slack taken up if asked.
bool solve_start(FingertipModel& model, const IkProblem& problem, const IkOptions& options,
                 Eigen::VectorXd& x0) {
  const int n = model.num_rest_lengths();
  bool start_ok = model.solve(x0, problem.base);
  if (start_ok && options.take_up_slack) {
    const Eigen::VectorXd taut = model.taut_lengths();
    if (taut.size() == n) {
      constexpr double kPreStretch = 1e-6;  // m
      Eigen::VectorXd x = x0;
      for (int g = 0; g < n; ++g)
        if (std::isfinite(taut[g]) && x[g] > taut[g])
          x[g] = std::clamp(taut[g] - kPreStretch, problem.lower[g], problem.upper[g]);
      if (x != x0) {
        x0 = x;
        start_ok = model.solve(x0, problem.base);
      }
    }
  }
  return start_ok;
}

// Step 4 of solve_tendon_ik: the objective's scale at the start (the model's last solve).
double objective_scale(const FingertipModel& model, const IkProblem& problem, bool start_ok) {
  // The objective's scale, for a tolerance that means the same for every objective and target.
  double scale_length = 0.01;
  if (start_ok) {
    const Eigen::MatrixXd tips = model.fingertips();
    for (Eigen::Index i = 0; i < tips.rows(); ++i) {
      scale_length = std::max(scale_length, (tips.row(i).transpose() - problem.target).norm());
    }
  }
  return problem.objective == IkObjective::approach_c2 ? std::pow(scale_length, 4)
                                                       : std::pow(scale_length, 2);
}

// Step 5 of solve_tendon_ik: the backend's settings, the gradient tolerance times SCALE.
optim::Options backend_options(const IkProblem& problem, const IkOptions& options, double scale) {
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
  return o;
}

// Step 6 of solve_tendon_ik: the model's solves are trial points while this lives.
class TrialMode {
 public:
  explicit TrialMode(FingertipModel& model) : model_(model) { model_.set_trial_mode(true); }
  ~TrialMode() { model_.set_trial_mode(false); }
  TrialMode(const TrialMode&) = delete;
  TrialMode& operator=(const TrialMode&) = delete;

 private:
  FingertipModel& model_;
};

// Step 6a of solve_tendon_ik: the result when the start X0 has no equilibrium.
IkResult no_equilibrium_at_start(const FingertipModel& model, const IkOptions& options,
                                 const Eigen::VectorXd& x0) {
  IkResult result;
  result.summary.method = options.method;
  result.summary.status = optim::Status::failed;
  result.summary.x = x0;
  result.summary.message = "no equilibrium at the initial rest lengths: " + model.last_error();
  result.status = IkStatus::equilibrium_failed;
  return result;
}

// Step 6b of solve_tendon_ik: the result of IkStrategy::direct reported at l* itself.
void report_direct_result(FingertipModel& model, const IkProblem& problem, int failed_evaluations,
                          IkResult& result) {
  result.failed_trials = failed_evaluations;
  result.status = IkStatus::optimizer;
  if (result.summary.x.size() == model.num_rest_lengths()) {
    // Report the fingertips of l* itself (the model may have last solved a rejected trial).
    if (!model.solve(result.summary.x, problem.base)) {
      result.status = IkStatus::equilibrium_failed;
      result.summary.message += (result.summary.message.empty() ? "" : "; ") + model.last_error();
    }
  }
  if (failed_evaluations > 0) {
    result.summary.message += (result.summary.message.empty() ? "" : "; ") +
                              std::to_string(failed_evaluations) +
                              " evaluations without equilibrium";
  }
}

// Step 7 of solve_tendon_ik: the result's fields from its summary and the model at l*.
void complete_result(const FingertipModel& model, const IkOptions& options, const Setup& setup,
                     int solves_before, IkResult& result) {
  result.strategy = options.strategy;
  result.initial_rest_lengths = setup.problem.x0;
  result.gradient_tolerance = setup.options.gradient_tolerance;
  result.rest_lengths = result.summary.x;
  result.objective = result.summary.objective;
  result.initial_objective = result.summary.initial_objective;
  result.kkt_error = result.summary.kkt_error;
  result.iterations = result.summary.iterations;
  if (result.status != IkStatus::equilibrium_failed) result.fingertips = model.fingertips();
  result.solves = model.equilibrium_solves() - solves_before;
}

}  // namespace

std::string to_string(IkStrategy strategy) {
  return strategy == IkStrategy::direct ? "direct" : "trust-region";
}

IkStrategy ik_strategy_from_string(const std::string& name, const std::string& field) {
  if (name == "trust-region") return IkStrategy::trust_region;
  if (name == "direct") return IkStrategy::direct;
  throw unknown_name_error(field, "IK strategy", name, {"trust-region", "direct"});
}

bool IkOptions::is_valid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (!(gradient_tolerance > 0.0)) return fail("gradient_tolerance must be > 0");
  if (!(step_tolerance_m >= 0.0)) return fail("step_tolerance_m must be >= 0");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(time_limit_s > 0.0)) return fail("time_limit_s must be > 0");
  if (!(min_trust_radius_m > 0.0 && trust_radius_m >= min_trust_radius_m &&
        max_trust_radius_m >= trust_radius_m && std::isfinite(max_trust_radius_m))) {
    return fail("trust radii must satisfy 0 < min <= initial <= max < inf");
  }
  if (!(edge_tolerance_m >= 0.0)) return fail("edge_tolerance_m must be >= 0");
  if (!(min_step_m >= 0.0 && max_step_m >= min_step_m))
    return fail("step norms must satisfy 0 <= min_step_m <= max_step_m");
  return true;
}

std::vector<std::string> ik_method_names() {
  return {"ipopt",       "nlopt",  "nlopt-lbfgs",     "nlopt-mma",
          "nlopt-slsqp", "thesis", "gradient-descent"};
}

optim::Method ik_method_from_string(const std::string& name, const std::string& field) {
  if (name == "nlopt") return optim::Method::nlopt_lbfgs;
  for (const auto& allowed : ik_method_names()) {
    if (name == allowed) return optim::method_from_string(name);
  }
  throw unknown_name_error(field, "IK method", name, ik_method_names());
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

std::string IkResult::status_name() const {
  switch (status) {
    case IkStatus::equilibrium_failed:
      return "equilibrium_failed";
    case IkStatus::solvable_edge:
      return "solvable_edge";
    case IkStatus::optimizer:
      break;
  }
  return optim::to_string(summary.status);
}

std::string IkResult::brief_report() const {
  return "IK " + status_name() + " (" + to_string(strategy) + "): " + summary.brief_report() +
         ", " + std::to_string(solves) + " equilibrium solves";
}

IkResult solve_tendon_ik(FingertipModel& model, const IkProblem& problem,
                         const IkOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  check_inputs(model, problem, options);
  const int solves_before = model.equilibrium_solves();

  Setup setup;
  int failed_evaluations = 0;
  setup.problem = true_problem(model, problem, failed_evaluations);
  const bool start_ok = solve_start(model, problem, options, setup.problem.x0);
  setup.options = backend_options(problem, options, objective_scale(model, problem, start_ok));

  IkResult result;
  {
    // From here on the model's solves are trial points (the start has been solved in full).
    const TrialMode trial_mode(model);
    if (!start_ok) {
      result = no_equilibrium_at_start(model, options, setup.problem.x0);
    } else if (options.strategy == IkStrategy::trust_region) {
      result = detail::solve_trust_region(model, problem, options, setup);
    } else {
      result = solve_direct(options, setup);
      report_direct_result(model, problem, failed_evaluations, result);
    }
    complete_result(model, options, setup, solves_before, result);
    result.time_s = seconds_since(start);
    result.summary.time_s = result.time_s;
  }
  return result;
}

}  // namespace softdrone::ik
