// The model-based trust region of the tendon IK (IkStrategy::trust_region, tendon_ik.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "softdrone/ik/tendon_ik_detail.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone::ik::detail {
namespace {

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

}  // namespace

IkResult solve_trust_region(FingertipModel& model, const IkProblem& problem,
                            const IkOptions& options, const Setup& setup) {
  return TrustRegionSolve(model, problem, options, setup).solve();
}

}  // namespace softdrone::ik::detail
