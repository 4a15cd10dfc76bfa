#pragma once
// Internal to lib/softdrone/optim: the objective as the backends see it. Counts evaluations, caches
// the last point (Ipopt asks for f and grad f at the same x separately) and the best bound-
// feasible one (a backend's answer is usually its best point), and knows the deadline.
#include <Eigen/Core>
#include <chrono>
#include <limits>

#include "softdrone/optim/optimizer.hpp"

namespace softdrone::optim::detail {

class Evaluator {
 public:
  Evaluator(const Problem& problem, const Options& options);

  // f(X) and, when GRADIENT is non-null, grad f(X). The gradient is computed on every call
  // when the method uses gradients (the adjoint is cheap next to the forward solve, and a
  // second forward solve at the same point would not be).
  double value(const Eigen::VectorXd& x, Eigen::VectorXd* gradient);
  void inequality(const Eigen::VectorXd& x, Eigen::VectorXd& values, Eigen::MatrixXd* jacobian);
  void equality(const Eigen::VectorXd& x, Eigen::VectorXd& values, Eigen::MatrixXd* jacobian);

  // True when value(X, ...) would be answered without calling the objective (the last point,
  // or the best one, with a gradient when asked for).
  bool cached(const Eigen::VectorXd& x, bool want_gradient) const;
  bool past_deadline() const;
  double elapsed_s() const;
  int function_evaluations() const { return m_function_evaluations; }
  int gradient_evaluations() const { return m_gradient_evaluations; }
  // The lowest finite objective seen (bound-feasible by construction of the backends).
  bool has_best() const { return m_has_best; }
  const Eigen::VectorXd& best_x() const { return m_best_x; }
  double best_value() const { return m_best_value; }

  const Problem& problem() const { return m_problem; }
  const Options& options() const { return m_options; }

 private:
  const Problem& m_problem;
  const Options& m_options;
  bool m_always_gradient;
  std::chrono::steady_clock::time_point m_start;
  int m_function_evaluations = 0;
  int m_gradient_evaluations = 0;
  bool m_cache_valid = false;
  bool m_cache_has_gradient = false;
  Eigen::VectorXd m_cache_x;
  double m_cache_value = 0.0;
  Eigen::VectorXd m_cache_gradient;
  bool m_has_best = false;
  Eigen::VectorXd m_best_x;
  double m_best_value = std::numeric_limits<double>::infinity();
  bool m_best_has_gradient = false;
  Eigen::VectorXd m_best_gradient;
};

// What a backend found; minimize() completes the Summary (KKT error, projection, report).
struct BackendResult {
  Status status = Status::failed;
  Eigen::VectorXd x;
  int iterations = 0;
  std::string message;
};

BackendResult run_ipopt(Evaluator& evaluator, const Eigen::VectorXd& x0);
BackendResult run_nlopt(Evaluator& evaluator, const Eigen::VectorXd& x0);
BackendResult run_gradient_descent(Evaluator& evaluator, const Eigen::VectorXd& x0);

// The projected gradient |x - P(x - g)|_inf over the bounds of PROBLEM.
double projected_gradient_norm(const Problem& problem, const Eigen::VectorXd& x,
                               const Eigen::VectorXd& gradient);
Eigen::VectorXd lower_or_inf(const Problem& problem);
Eigen::VectorXd upper_or_inf(const Problem& problem);

}  // namespace softdrone::optim::detail
