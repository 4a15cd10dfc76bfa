#pragma once
// A reusable derivative checker (Ceres gradient_checker habit): compares an analytic gradient
// with central differences of the value, and an analytic Hessian with central differences of
// the analytic gradient. Every energy term is tested with it; so is a deliberately wrong one.
#include <Eigen/Core>
#include <functional>
#include <string>

namespace softdrone {

// Value at X; writes the gradient / Hessian when non-null.
using ScalarFunction = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* gradient,
                                            Eigen::MatrixXd* hessian)>;

struct DerivativeCheckOptions {
  double step = 1e-6;       // central-difference step, in the units of x
  double tolerance = 1e-6;  // on the relative errors below
  bool check_hessian = true;
  bool is_valid(std::string* error = nullptr) const;
};

struct DerivativeCheckResult {
  // |analytic - finite difference| / max(|analytic|, |finite difference|), as 2-norm (gradient)
  // and Frobenius norm (Hessian); 0 when both are exactly zero.
  double gradient_error = 0.0;
  double hessian_error = 0.0;
  double hessian_asymmetry = 0.0;  // |H - H^T| / |H|
  bool ok = false;
  std::string report() const;  // one line
};

DerivativeCheckResult check_derivatives(const ScalarFunction& f, const Eigen::VectorXd& x,
                                        const DerivativeCheckOptions& options = {});

}  // namespace softdrone
