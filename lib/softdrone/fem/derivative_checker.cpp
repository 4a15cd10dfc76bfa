#include "softdrone/fem/derivative_checker.hpp"

#include <algorithm>
#include <sstream>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

double relative(double difference, double a, double b) {
  const double scale = std::max(a, b);
  return scale == 0.0 ? 0.0 : difference / scale;
}

}  // namespace

bool DerivativeCheckOptions::is_valid(std::string* error) const {
  if (!(step > 0.0)) {
    if (error) *error = "step must be in (0, inf)";
    return false;
  }
  if (!(tolerance > 0.0)) {
    if (error) *error = "tolerance must be in (0, inf)";
    return false;
  }
  return true;
}

std::string DerivativeCheckResult::report() const {
  std::ostringstream s;
  s << (ok ? "derivatives ok" : "derivatives WRONG") << ": gradient rel. error " << gradient_error
    << ", Hessian rel. error " << hessian_error << ", Hessian asymmetry " << hessian_asymmetry;
  return s.str();
}

DerivativeCheckResult check_derivatives(const ScalarFunction& f, const Eigen::VectorXd& x,
                                        const DerivativeCheckOptions& options) {
  std::string error;
  if (!options.is_valid(&error)) throw InputError("derivative check: " + error);
  const Eigen::Index n = x.size();
  Eigen::VectorXd g(n);
  Eigen::MatrixXd h(n, n);
  f(x, &g, options.check_hessian ? &h : nullptr);
  Eigen::VectorXd g_fd(n);
  Eigen::MatrixXd h_fd(n, n);
  Eigen::VectorXd xp = x, gp(n), gm(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double h_i = options.step;
    xp[i] = x[i] + h_i;
    const double fp = f(xp, options.check_hessian ? &gp : nullptr, nullptr);
    xp[i] = x[i] - h_i;
    const double fm = f(xp, options.check_hessian ? &gm : nullptr, nullptr);
    xp[i] = x[i];
    g_fd[i] = (fp - fm) / (2.0 * h_i);
    if (options.check_hessian) h_fd.col(i) = (gp - gm) / (2.0 * h_i);
  }
  DerivativeCheckResult r;
  r.gradient_error = relative((g - g_fd).norm(), g.norm(), g_fd.norm());
  if (options.check_hessian) {
    r.hessian_error = relative((h - h_fd).norm(), h.norm(), h_fd.norm());
    r.hessian_asymmetry = relative((h - h.transpose()).norm(), h.norm(), 0.0);
  }
  r.ok = r.gradient_error <= options.tolerance && r.hessian_error <= options.tolerance &&
         r.hessian_asymmetry <= options.tolerance;
  return r;
}

}  // namespace softdrone
