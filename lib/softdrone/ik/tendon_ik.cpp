#include "softdrone/ik/tendon_ik.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "softdrone/io/input_error.hpp"

namespace softdrone::ik {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string scientific(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2e", value);
  return buffer;
}

// F by 3 dC/dfingertips as the 3F vector of fingertip_jacobian()'s rows (3i + k).
Eigen::VectorXd flatten(const Eigen::MatrixXd& per_tip) {
  const Eigen::MatrixXd t = per_tip.transpose();
  return Eigen::Map<const Eigen::VectorXd>(t.data(), t.size());
}

double projected_gradient(const Eigen::VectorXd& x, const Eigen::VectorXd& g,
                          const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  return (x - (x - g).cwiseMax(lower).cwiseMin(upper)).lpNorm<Eigen::Infinity>();
}

// What both strategies share: the problem as lib/softdrone/optim sees it and the settings of a
// backend.
struct Setup {
  optim::Problem problem;  // the true objective C(Y(l)) on the travel
  optim::Options options;  // backend options with the absolute gradient tolerance
};

// Model-based trust region (IkStrategy::trust_region, see tendon_ik.hpp), as the state of one
// solve and its steps.
class TrustRegionSolve {
 public:
  TrustRegionSolve(FingertipModel& model, const IkProblem& problem, const IkOptions& options,
                   const Setup& setup)
      : start_(std::chrono::steady_clock::now()),
        model_(model),
        problem_(problem),
        options_(options),
        setup_(setup),
        lower_(setup.problem.lower),
        upper_(setup.problem.upper),
        tolerance_(setup.options.gradient_tolerance) {}

  // The whole solve: the start, the iterations, and l* with the summary.
  IkResult solve() {
    optim::Summary& s = r_.summary;
    s.method = options_.method;
    x_ = setup_.problem.x0;
    s.function_evaluations = 1;
    if (!model_.solve(x_, problem_.base)) {
      r_.status = IkStatus::equilibrium_failed;
      s.status = optim::Status::failed;
      s.x = x_;
      s.message = "no equilibrium at the initial rest lengths: " + model_.last_error();
      s.time_s = seconds_since(start_);
      return r_;
    }
    take();
    s.gradient_evaluations = 1;
    s.initial_objective = f_;
    set_up_model();
    radius_ = options_.trust_radius_m;
    s.status = optim::Status::max_iterations;
    for (;;) {
      if (stop_before_step()) break;
      ++s.iterations;
      if (!step()) break;
    }
    finish();
    return r_;
  }

 private:
  // The outcome of solving at a trial point.
  struct Trial {
    double ratio = -std::numeric_limits<double>::infinity();  // actual over predicted decrease
    double f_trial = std::numeric_limits<double>::quiet_NaN();
    bool at_edge = false;  // no equilibrium there, within the edge tolerance: the solve ends
  };

  // The accepted point: its fingertips, C, dC/dtips, the fingertip Jacobian and dC/dl.
  void take() {
    tips_ = model_.fingertips();
    f_ = fingertip_objective(problem_.objective, tips_, problem_.target, &dc_dtips_);
    jacobian_ = model_.fingertip_jacobian();
    g_ = jacobian_.transpose() * flatten(dc_dtips_);  // dC/dl = (dy/dl)^T dC/dy
  }

  // A trial point the (capped) trial solve gave up on, solved once more with full effort (the
  // scene's Newton budget and continuation) before it is taken to have no equilibrium.
  bool solve_in_full(const Eigen::VectorXd& l) {
    model_.set_trial_mode(false);
    const bool ok = model_.solve(l, problem_.base);
    model_.set_trial_mode(true);
    return ok;
  }

  // The model m(l) = C(y_k + J (l - l_k)) + 1/2 p^T S p, p = l - l_k, minimised by the method.
  // The linearised tips miss the curvature of l -> y (sum_i dC/dy_i d2y_i/dl2); S estimates it
  // by the structured secant of NL2SOL (Dennis, Gay & Welsch 1981): S s = (J_new - J_old)^T
  // dC/dy(y_new), symmetric rank-one updates, so that the model's Hessian sees what C does.
  void set_up_model() {
    const Eigen::Index n = x_.size();
    curvature_ = Eigen::MatrixXd::Zero(n, n);
    sub_.objective = [this](const Eigen::VectorXd& l, Eigen::VectorXd* gradient) {
      const Eigen::VectorXd p = l - x_;
      const Eigen::VectorXd dy = jacobian_ * p;
      const Eigen::MatrixXd moved =
          tips_ + Eigen::Map<const Eigen::MatrixXd>(dy.data(), 3, tips_.rows()).transpose();
      Eigen::MatrixXd d;
      const Eigen::VectorXd sp = curvature_ * p;
      const double c =
          fingertip_objective(problem_.objective, moved, problem_.target, gradient ? &d : nullptr) +
          0.5 * p.dot(sp);
      if (gradient) *gradient = jacobian_.transpose() * flatten(d) + sp;
      return c;
    };
    sub_options_ = setup_.options;
    sub_options_.gradient_tolerance = 1e-3 * tolerance_;
    sub_options_.max_iterations = 1000;
    sub_options_.time_limit_s = std::numeric_limits<double>::infinity();
  }

  // Whether the solve stops before the next step (converged, out of budget, region too small);
  // sets the summary's status.
  bool stop_before_step() {
    optim::Summary& s = r_.summary;
    if (projected_gradient(x_, g_, lower_, upper_) <= tolerance_) {
      s.status = optim::Status::converged;
      return true;
    }
    if (s.iterations >= options_.max_iterations) {
      s.status = optim::Status::max_iterations;
      return true;
    }
    if (seconds_since(start_) > options_.time_limit_s) {
      s.status = optim::Status::time_limit;
      return true;
    }
    if (radius_ < options_.min_trust_radius_m) {
      s.status = optim::Status::parameter_tolerance;
      s.message = "trust region below " + scientific(options_.min_trust_radius_m) + " m";
      return true;
    }
    return false;
  }

  // One iteration: minimise the model in the region, try its minimiser, accept or shrink.
  // Returns false when the solve ends.
  bool step() {
    optim::Summary& s = r_.summary;
    sub_.x0 = x_;
    sub_.lower = lower_.cwiseMax((x_.array() - radius_).matrix());
    sub_.upper = upper_.cwiseMin((x_.array() + radius_).matrix());
    const optim::Summary model_step = optim::minimize(sub_, sub_options_);
    sub_evaluations_ += model_step.function_evaluations;
    const Eigen::VectorXd trial = model_step.x;
    const double predicted = f_ - model_step.objective;
    const double length = (trial - x_).lpNorm<Eigen::Infinity>();
    if (!(predicted > 1e-14 * std::abs(f_)) || !(length > 0.0)) {
      // The model sees no descent inside the region although the gradient is not small: the
      // model is poor at this scale (a kink of a one-sided tendon); shrink.
      radius_ *= 0.25;
      return true;
    }
    if (length < options_.step_tolerance_m) {
      s.status = optim::Status::parameter_tolerance;
      s.message = "step below " + scientific(options_.step_tolerance_m) + " m";
      return false;
    }
    const Trial t = try_point(trial, length, predicted);
    if (t.at_edge) return false;
    if (t.ratio >= 0.1) return accept(trial, length, t.ratio);
    if (std::isfinite(t.f_trial)) {
      radius_ = 0.25 * length;
    } else {
      unsolved_ = trial;
      radius_ = 0.5 * length;
    }
    return true;
  }

  // Solves at TRIAL, LENGTH from the accepted point: the true decrease against the PREDICTED
  // one, or no equilibrium (an edge of the solvable set when the trial is close enough).
  Trial try_point(const Eigen::VectorXd& trial, double length, double predicted) {
    optim::Summary& s = r_.summary;
    ++s.function_evaluations;
    Trial t;
    bool solved = model_.solve(trial, problem_.base);
    if (!solved && length <= options_.edge_tolerance_m) solved = solve_in_full(trial);
    if (solved) {
      t.f_trial =
          fingertip_objective(problem_.objective, model_.fingertips(), problem_.target, nullptr);
      t.ratio = (f_ - t.f_trial) / predicted;
    } else {
      ++r_.failed_trials;  // no equilibrium there: a rejected step
      if (length <= options_.edge_tolerance_m) {
        r_.status = IkStatus::solvable_edge;
        s.status = optim::Status::parameter_tolerance;
        s.message = "no equilibrium " + scientific(length) + " m from l* in the descent direction";
        t.at_edge = true;
      }
    }
    return t;
  }

  // Moves to TRIAL: updates the curvature estimate and the radius. Returns false when the
  // solve ends (at an edge of the solvable set).
  bool accept(const Eigen::VectorXd& trial, double length, double ratio) {
    optim::Summary& s = r_.summary;
    const Eigen::VectorXd step_taken = trial - x_;
    const Eigen::MatrixXd old_jacobian = jacobian_;
    x_ = trial;
    take();
    update_curvature(step_taken, old_jacobian);
    ++accepted_;
    ++s.gradient_evaluations;
    if (ratio > 0.75 && length > 0.99 * radius_) {
      radius_ = std::min(2.0 * radius_, options_.max_trust_radius_m);
    }
    return !bisect_towards_unsolved();
  }

  // SR1 on the structured secant (skipped when the denominator is negligible).
  void update_curvature(const Eigen::VectorXd& step_taken, const Eigen::MatrixXd& old_jacobian) {
    const Eigen::VectorXd secant = (jacobian_ - old_jacobian).transpose() * flatten(dc_dtips_);
    const Eigen::VectorXd v = secant - curvature_ * step_taken;
    const double denominator = v.dot(step_taken);
    if (std::abs(denominator) > 1e-8 * v.norm() * step_taken.norm()) {
      curvature_ += v * v.transpose() / denominator;
    }
  }

  // Towards a point without equilibrium, bisect: at most half way there. Returns true when that
  // point, solved in full, still has none and is within the edge tolerance: the solve ends there.
  bool bisect_towards_unsolved() {
    if (unsolved_.size() == 0) return false;
    optim::Summary& s = r_.summary;
    const double gap = (unsolved_ - x_).lpNorm<Eigen::Infinity>();
    radius_ = std::min(radius_, 0.5 * gap);
    const bool at_edge =
        gap <= options_.edge_tolerance_m && projected_gradient(x_, g_, lower_, upper_) > tolerance_;
    if (at_edge && solve_in_full(unsolved_)) {
      unsolved_.resize(0);  // it has one after all: no edge there
    } else if (at_edge) {
      r_.status = IkStatus::solvable_edge;
      s.status = optim::Status::parameter_tolerance;
      s.message = "no equilibrium " + scientific(gap) + " m from l* in the descent direction";
      return true;
    }
    return false;
  }

  // Leaves the model at l* (a remembered point: no solve; else in full, as it was accepted) and
  // completes the summary.
  void finish() {
    optim::Summary& s = r_.summary;
    if (!model_.solve(x_, problem_.base) && !solve_in_full(x_)) {
      r_.status = IkStatus::equilibrium_failed;
      s.status = optim::Status::failed;
    }
    s.x = x_;
    s.objective = f_;
    s.kkt_error = projected_gradient(x_, g_, lower_, upper_);
    s.time_s = seconds_since(start_);
    const std::string detail = std::to_string(accepted_) + " accepted steps, " +
                               std::to_string(r_.failed_trials) + " trials without equilibrium, " +
                               std::to_string(sub_evaluations_) + " model evaluations by " +
                               optim::to_string(options_.method) + ", radius " +
                               scientific(radius_) + " m";
    s.message = s.message.empty() ? detail : s.message + "; " + detail;
  }

  const std::chrono::steady_clock::time_point start_;
  FingertipModel& model_;
  const IkProblem& problem_;
  const IkOptions& options_;
  const Setup& setup_;
  const Eigen::VectorXd& lower_;
  const Eigen::VectorXd& upper_;
  const double tolerance_;
  IkResult r_;

  Eigen::VectorXd x_;  // the accepted point, and what take() derives from it
  Eigen::MatrixXd tips_, dc_dtips_, jacobian_;
  double f_ = 0.0;
  Eigen::VectorXd g_;

  Eigen::MatrixXd curvature_;  // S, the structured secant estimate
  optim::Problem sub_;         // the model on the region
  optim::Options sub_options_;
  int sub_evaluations_ = 0, accepted_ = 0;
  Eigen::VectorXd unsolved_;  // the last trial without equilibrium
  double radius_ = 0.0;
};

// Model-based trust region (IkStrategy::trust_region, see tendon_ik.hpp).
IkResult solve_trust_region(FingertipModel& model, const IkProblem& problem,
                            const IkOptions& options, const Setup& setup) {
  return TrustRegionSolve(model, problem, options, setup).solve();
}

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
      result = solve_trust_region(model, problem, options, setup);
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
