#pragma once
// A reusable derivative checker (after Ceres' gradient_checker.h): compares an analytic
// gradient or Jacobian with central finite differences.
#include <Eigen/Core>
#include <functional>

#include "softdrone/optim/optimizer.hpp"

namespace softdrone::optim {

struct GradientCheck {
  Eigen::VectorXd analytic;
  Eigen::VectorXd numeric;
  // max_i |analytic_i - numeric_i| / max(|numeric|_inf, floor)
  double relative_error = 0.0;
  double absolute_error = 0.0;
  bool passed(double tolerance) const { return relative_error <= tolerance; }
};

// Central differences of OBJECTIVE at X with step STEP * max(1, |x_i|) per coordinate. FLOOR
// keeps the relative error meaningful where the gradient vanishes.
GradientCheck check_gradient(const Objective& objective, const Eigen::VectorXd& x,
                             double step = 1e-6, double floor = 1e-12);

// A vector function F(x) -> values, with its Jacobian when JACOBIAN is non-null.
using VectorFunction = std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd& values,
                                          Eigen::MatrixXd* jacobian)>;

struct JacobianCheck {
  Eigen::MatrixXd analytic;
  Eigen::MatrixXd numeric;
  double relative_error = 0.0;  // max |A - N| / max(|N|_max, floor)
  bool passed(double tolerance) const { return relative_error <= tolerance; }
};

JacobianCheck check_jacobian(const VectorFunction& function, const Eigen::VectorXd& x,
                             double step = 1e-6, double floor = 1e-12);

}  // namespace softdrone::optim
