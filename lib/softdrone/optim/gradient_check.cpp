#include "softdrone/optim/gradient_check.hpp"

#include <algorithm>
#include <cmath>

namespace softdrone::optim {

GradientCheck check_gradient(const Objective& objective, const Eigen::VectorXd& x, double step,
                             double floor) {
  GradientCheck check;
  check.analytic = Eigen::VectorXd::Zero(x.size());
  objective(x, &check.analytic);
  check.numeric = Eigen::VectorXd::Zero(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = step * std::max(1.0, std::abs(x[i]));
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    check.numeric[i] = (objective(xp, nullptr) - objective(xm, nullptr)) / (2.0 * h);
  }
  check.absolute_error = (check.analytic - check.numeric).lpNorm<Eigen::Infinity>();
  check.relative_error =
      check.absolute_error / std::max(check.numeric.lpNorm<Eigen::Infinity>(), floor);
  return check;
}

JacobianCheck check_jacobian(const VectorFunction& function, const Eigen::VectorXd& x, double step,
                             double floor) {
  JacobianCheck check;
  Eigen::VectorXd values;
  function(x, values, &check.analytic);
  check.numeric.setZero(values.size(), x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = step * std::max(1.0, std::abs(x[i]));
    Eigen::VectorXd xp = x, xm = x, vp, vm;
    xp[i] += h;
    xm[i] -= h;
    function(xp, vp, nullptr);
    function(xm, vm, nullptr);
    check.numeric.col(i) = (vp - vm) / (2.0 * h);
  }
  const double scale = std::max(check.numeric.cwiseAbs().maxCoeff(), floor);
  check.relative_error = (check.analytic - check.numeric).cwiseAbs().maxCoeff() / scale;
  return check;
}

}  // namespace softdrone::optim
