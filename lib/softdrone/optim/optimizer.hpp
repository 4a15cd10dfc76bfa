#pragma once
// The one optimizer interface of softdrone (docs/architecture.md: studies never touch an Ipopt TNLP
// or an nlopt_opt directly). A Problem describes a smooth (or, for the derivative-free methods,
// merely continuous) minimisation
//
//   min_x f(x)   subject to   lower <= x <= upper,   g(x) <= 0,   h(x) = 0,
//
// Options pick the backend and the stopping rules, and minimize() returns a Ceres-style Summary:
// a termination status, the best point, counts, time, a KKT error and a one-line report. A
// solver that stops early says so in the status; it does not throw and does not pretend.
#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace softdrone::optim {

// f(X); when GRADIENT is non-null it is resized by the caller to x.size() and must be filled
// with df/dx. A non-finite return value means "cannot evaluate here" (for example an
// equilibrium solve that failed); the gradient-based backends then shorten the step.
// Throwing (for example ComputationError) stops the solve with Status::failed.
using Objective = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* gradient)>;

// Constraint values c(X) (VALUES, resized by the caller to the constraint count) and, when
// JACOBIAN is non-null, the dense #constraints by #x Jacobian dc/dx (resized by the caller).
using Constraints = std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd& values,
                                       Eigen::MatrixXd* jacobian)>;

struct Problem {
  // Dimension n = x0.size(). LOWER/UPPER: n-vectors; use +-infinity for free variables. Empty
  // vectors mean unbounded.
  Eigen::VectorXd x0;
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  Objective objective;
  // General inequality constraints g(x) <= 0 (num_inequality of them) and equality
  // constraints h(x) = 0 (num_equality), with Jacobians.
  int num_inequality = 0;
  Constraints inequality;
  int num_equality = 0;
  Constraints equality;

  int dimension() const { return static_cast<int>(x0.size()); }
  bool has_bounds() const;
  // False (with a reason in ERROR) if sizes disagree, lower > upper, x0 is not finite, or a
  // callback is missing.
  bool is_valid(std::string* error) const;
};

enum class Method {
  ipopt,             // interior point, limited-memory Hessian; the default
  nlopt_lbfgs,       // NLopt LD_LBFGS (bounds only)
  nlopt_mma,         // NLopt LD_MMA (bounds and inequalities)
  nlopt_slsqp,       // NLopt LD_SLSQP (bounds, inequalities, equalities)
  nlopt_bobyqa,      // NLopt LN_BOBYQA, derivative-free (bounds only)
  nlopt_cobyla,      // NLopt LN_COBYLA, derivative-free (bounds, inequalities, equalities)
  gradient_descent,  // the thesis' projected gradient descent with Armijo backtracking
};

// "ipopt", "nlopt-lbfgs", "nlopt-mma", "nlopt-slsqp", "nlopt-bobyqa", "nlopt-cobyla",
// "gradient-descent" (alias "thesis").
std::string to_string(Method method);
// Throws InputError naming FIELD (a JSON key or an option) and the allowed names.
Method method_from_string(const std::string& name, const std::string& field = "method");
std::vector<std::string> method_names();
bool method_uses_gradient(Method method);
bool method_supports_inequality(Method method);
bool method_supports_equality(Method method);

// The thesis' gradient descent (Sec. 2.2.2, footnote 2): the trial step is
// -learning_rate * grad f, its norm clamped to [min_step_norm, max_step_norm] (1 and 10 cm for
// tendon lengths in metres), and backtracked by t <- armijo_alpha * t until the Armijo-Goldstein
// sufficient decrease f(x+) <= f(x) + armijo_beta * grad f . (x+ - x) holds, where
// x+ = P(x + t s) is projected onto the bounds.
struct GradientDescentOptions {
  double learning_rate = 1.0;
  double armijo_alpha = 0.5;  // step shrink factor, in (0, 1)
  double armijo_beta = 0.1;   // sufficient decrease constant, in (0, 1)
  double min_step_norm = 0.0;
  double max_step_norm = std::numeric_limits<double>::infinity();
  int max_backtracks = 30;
};

struct Options {
  Method method = Method::ipopt;
  // Converged when the KKT error (for bounds only: the projected gradient
  // |x - P(x - grad f)|_inf) is at most this.
  double gradient_tolerance = 1e-8;
  // Relative change of f per iteration below which the solve stops (0 disables; Ipopt ignores).
  double function_tolerance = 0.0;
  // Relative change of x per iteration below which the solve stops (0 disables; Ipopt ignores).
  double parameter_tolerance = 0.0;
  // Allowed violation of g <= 0 and h = 0 at a point called converged.
  double constraint_tolerance = 1e-8;
  int max_iterations = 1000;
  // 0: no limit of its own (NLopt counts evaluations, not iterations: it gets max_iterations).
  int max_function_evaluations = 0;
  double time_limit_s = std::numeric_limits<double>::infinity();
  // Ipopt: "limited-memory" (L-BFGS) Hessian; no exact Hessian is ever required.
  int ipopt_print_level = 0;
  GradientDescentOptions gradient_descent;

  bool is_valid(std::string* error) const;
};

enum class Status {
  converged,                 // KKT / projected-gradient tolerance met
  function_tolerance,        // f stopped changing (relative function_tolerance)
  parameter_tolerance,       // x stopped changing (relative parameter_tolerance)
  max_iterations,            // iteration limit reached before convergence
  max_function_evaluations,  // evaluation limit reached before convergence
  time_limit,                // wall-time limit reached before convergence
  line_search_failed,        // no step with sufficient decrease (gradient descent)
  infeasible,                // the backend reports the constraints cannot be met
  failed,                    // the backend or an evaluation failed; see message
  invalid_input,             // the problem or options were rejected; see message
};
std::string to_string(Status status);

struct Summary {
  Status status = Status::failed;
  Method method = Method::ipopt;
  Eigen::VectorXd x;  // the best point found; always inside the bounds
  double objective = std::numeric_limits<double>::quiet_NaN();
  double initial_objective = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;
  int function_evaluations = 0;  // objective evaluations (with or without gradient)
  int gradient_evaluations = 0;
  double time_s = 0.0;
  // KKT error at x: inf-norm of the projected Lagrangian gradient, with least-squares
  // multipliers on the active constraints (negative inequality multipliers count as error).
  // NaN for derivative-free methods.
  double kkt_error = std::numeric_limits<double>::quiet_NaN();
  double constraint_violation = 0.0;  // max(g_+, |h|)
  std::string message;                // backend detail

  // Converged to a stationary point by one of the convergence tests.
  bool converged() const;
  // "ipopt: converged, f = 1.2e-04 (from 3.1e-01), 12 iterations, 15 evaluations, 0.012 s,
  // KKT 3.1e-09"
  std::string brief_report() const;
};

// Runs the backend of OPTIONS.method on PROBLEM. Never throws for a failed or invalid solve:
// the status says what happened.
Summary minimize(const Problem& problem, const Options& options);

// The KKT error of Summary::kkt_error at X (evaluates the objective gradient and the
// constraint Jacobians once). ACTIVE_TOLERANCE decides which inequalities and bounds count as
// active.
double kkt_error(const Problem& problem, const Eigen::VectorXd& x, double active_tolerance = 1e-7);
// max(max_i g_i(x)_+, max_j |h_j(x)|) (0 without general constraints).
double constraint_violation(const Problem& problem, const Eigen::VectorXd& x);
// X clamped into [lower, upper].
Eigen::VectorXd project_onto_bounds(const Problem& problem, const Eigen::VectorXd& x);

}  // namespace softdrone::optim
