#include "softdrone/dynamics/contact_barrier.hpp"

#include <cmath>
#include <limits>

namespace softdrone {

bool BarrierContactOptions::is_valid(std::string* error) const {
  auto check = [&](double value, bool positive, const char* what) {
    if ((positive ? value > 0.0 : value >= 0.0) && std::isfinite(value)) return true;
    if (error)
      *error =
          std::string(what) + (positive ? " must be positive" : " must be >= 0") + " and finite";
    return false;
  };
  return check(distance, true, "contact distance (m)") &&
         check(stiffness, true, "contact stiffness (N/m)") &&
         check(friction, false, "friction coefficient") &&
         check(slip_velocity, true, "slip velocity (m/s)");
}

BarrierTerms contact_barrier(double d, const BarrierContactOptions& options) {
  const double dhat = options.distance, kappa = options.stiffness;
  BarrierTerms t;
  if (d >= dhat) return t;
  if (!(d > 0.0)) {
    t.value = std::numeric_limits<double>::infinity();
    return t;
  }
  const double r = d - dhat, l = std::log(d / dhat);
  t.value = -kappa * r * r * l;
  t.first = -kappa * (2.0 * r * l + r * r / d);
  t.second = -kappa * (2.0 * l + 4.0 * r / d - r * r / (d * d));
  return t;
}

FrictionSmoothing friction_smoothing(double y, double eps) {
  FrictionSmoothing f;
  if (y >= eps) {
    f.f0 = y;
    f.f1 = 1.0;
    return f;
  }
  f.f0 = -y * y * y / (3.0 * eps * eps) + y * y / eps + eps / 3.0;
  f.f1 = 2.0 * y / eps - y * y / (eps * eps);
  f.f1_prime = 2.0 / eps - 2.0 * y / (eps * eps);
  return f;
}

double friction_potential(const Eigen::Vector2d& u, double mu_lambda, double eps,
                          Eigen::Vector2d* gradient, Eigen::Matrix2d* hessian) {
  const double y = u.norm();
  const FrictionSmoothing f = friction_smoothing(y, eps);
  if (y < 1e-14 * eps) {  // the limit at u = 0: f1 / y -> 2 / eps
    if (gradient) *gradient = mu_lambda * 2.0 / eps * u;
    if (hessian) *hessian = mu_lambda * 2.0 / eps * Eigen::Matrix2d::Identity();
    return mu_lambda * f.f0;
  }
  const Eigen::Vector2d n = u / y;
  if (gradient) *gradient = mu_lambda * f.f1 * n;
  if (hessian)
    *hessian = mu_lambda * (f.f1_prime * n * n.transpose() +
                            f.f1 / y * (Eigen::Matrix2d::Identity() - n * n.transpose()));
  return mu_lambda * f.f0;
}

double gap_step_fraction(double d0, double d1) {
  if (d1 >= 0.1 * d0) return 1.0;
  return 0.9 * d0 / (d0 - d1);
}

}  // namespace softdrone
