#include "softdrone/control/theorem2_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

constexpr double half_pi = std::numbers::pi / 2;
constexpr double infinity = std::numeric_limits<double>::infinity();

void require_positive(double value, const char* field, const char* unit) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    std::ostringstream s;
    s << "must be in (0, inf) " << unit << ", got " << value;
    throw InputError("", field, s.str());
  }
}

// f(theta) = tau(theta) - k_r sin(theta - theta_d): zero at an equilibrium (6.35).
double equilibrium_residual(const PlanarParams& p, const LoadTorque& load, double theta,
                            double theta_d) {
  return load.torque(theta) - p.k_r * std::sin(theta - theta_d);
}

// Bisection on [a, b] with f(a) f(b) <= 0, to adjacent doubles.
double bisect(const PlanarParams& p, const LoadTorque& load, double theta_d, double a, double b) {
  double fa = equilibrium_residual(p, load, a, theta_d);
  if (fa == 0.0) return a;
  const double fb = equilibrium_residual(p, load, b, theta_d);
  if (fb == 0.0) return b;
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (a + b);
    if (m <= std::min(a, b) || m >= std::max(a, b)) break;
    const double fm = equilibrium_residual(p, load, m, theta_d);
    if (fm == 0.0) return m;
    if ((fm > 0.0) == (fa > 0.0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

bool is_stable_root(const PlanarParams& p, const LoadTorque& load, double theta, double theta_d) {
  const auto [lo, hi] = load.domain();
  const double h = 1e-6;
  const double a = std::max(lo, theta - h);
  const double b = std::min(hi, theta + h);
  const double slope =
      (equilibrium_residual(p, load, b, theta_d) - equilibrium_residual(p, load, a, theta_d)) /
      (b - a);
  return slope < 0.0;
}

}  // namespace

void PlanarParams::validate() const {
  require_positive(k_v, "k_v", "N s/m");
  require_positive(k_r, "k_r", "N m");
  require_positive(k_omega, "k_omega", "N m s");
  require_positive(mass, "mass", "kg");
  require_positive(inertia, "inertia", "kg m^2");
  require_positive(gravity, "gravity", "m/s^2");
  if (!(m_L >= 0.0) || !std::isfinite(m_L)) {
    std::ostringstream s;
    s << "must be in [0, inf) kg m, got " << m_L;
    throw InputError("", "m_L", s.str());
  }
}

void require_valid_theta_d(double theta_d, const std::string& field) {
  if (!(std::abs(theta_d) < half_pi)) {
    std::ostringstream s;
    s << "must be in (-pi/2, pi/2) rad (6.25), got " << theta_d;
    throw InputError("", field, s.str());
  }
}

double load_ratio(const PlanarParams& p) {
  return p.m_L * p.gravity / p.k_r;
}

double eta(const PlanarParams& p) {
  const double mu = load_ratio(p);
  return mu / std::sqrt(mu * mu + 1.0);
}

ThetaEqBounds theta_eq_bounds(const PlanarParams& p, double theta_d) {
  require_valid_theta_d(theta_d);
  const double mu = load_ratio(p);
  // (6.39); mu + cos(theta_d) > 0 by (6.25), so atan (not atan2) is the right branch.
  return {std::abs(std::atan(std::sin(theta_d) / (mu + std::cos(theta_d)))), std::abs(theta_d)};
}

double er_eq_bound(const PlanarParams& p, double theta_d) {
  require_valid_theta_d(theta_d);
  return eta(p) * std::abs(std::sin(theta_d));  // (6.42)
}

double er_eq_bound_tight(const PlanarParams& p, double theta_d) {
  require_valid_theta_d(theta_d);
  const double mu = load_ratio(p);
  return mu * std::abs(std::sin(theta_d)) / std::sqrt(mu * mu + 2.0 * mu * std::cos(theta_d) + 1.0);
}

double ev_stable(const PlanarParams& p, double evx, double s_dtheta) {
  const double s = std::abs(s_dtheta);
  if (!(1.0 - s > 0.0)) return infinity;
  return (std::abs(evx) * eta(p) + p.mass * p.gravity / p.k_v * s) / (1.0 - s);  // (6.61)
}

double evx_stable(const PlanarParams& p, double s_dtheta) {
  const double s = std::abs(s_dtheta);
  const double denominator = 1.0 - s - eta(p);
  if (!(denominator > 0.0)) return infinity;
  return p.mass * p.gravity / p.k_v * s / denominator;  // (6.62)
}

double evz_stable(const PlanarParams& p, double evx, double s_dtheta) {
  const double s = std::abs(s_dtheta);
  if (!(1.0 - s > 0.0)) return infinity;
  // (6.66)-(6.67), read with ||e_v|| <= |e_vx| + |e_vz| (the thesis prints >=, a typo: the
  // triangle inequality is what the step needs) and the final inequality as >=.
  return ((eta(p) + s) * std::abs(evx) + p.mass * p.gravity / p.k_v * s) / (1.0 - s);
}

ThetaEqResult solve_theta_eq(const PlanarParams& p, const LoadTorque& load, double theta_d,
                             int scan_points) {
  require_valid_theta_d(theta_d);
  ThetaEqResult out;
  const auto [dlo, dhi] = load.domain();
  const double lo = std::max(dlo, std::min(0.0, theta_d));
  const double hi = std::min(dhi, std::max(0.0, theta_d));
  // Scan the whole domain for every root.
  const int n = std::max(scan_points, 3);
  double prev_theta = dlo;
  double prev_f = equilibrium_residual(p, load, prev_theta, theta_d);
  auto add_root = [&](double r) {
    for (double q : out.roots) {
      if (std::abs(q - r) < 1e-10) return;
    }
    out.roots.push_back(r);
  };
  if (prev_f == 0.0) add_root(prev_theta);
  for (int i = 1; i < n; ++i) {
    const double theta = dlo + (dhi - dlo) * i / (n - 1);
    const double f = equilibrium_residual(p, load, theta, theta_d);
    if (f == 0.0) {
      add_root(theta);
    } else if ((f > 0.0) != (prev_f > 0.0) && prev_f != 0.0) {
      add_root(bisect(p, load, theta_d, prev_theta, theta));
    }
    prev_theta = theta;
    prev_f = f;
  }
  // The theorem interval first: (6.36)-(6.39) put theta_eq between 0 and theta_d.
  if (lo <= hi) {
    const double flo = equilibrium_residual(p, load, lo, theta_d);
    const double fhi = equilibrium_residual(p, load, hi, theta_d);
    if (flo == 0.0 || fhi == 0.0 || (flo > 0.0) != (fhi > 0.0)) {
      // When theta_d = 0 the interval is the point 0.
      const double r = flo == 0.0 && theta_d == 0.0 ? 0.0 : bisect(p, load, theta_d, lo, hi);
      add_root(r);
      out.found = true;
      out.theta = r;
      out.in_theorem_interval = true;
      out.stable = is_stable_root(p, load, r, theta_d);
    }
  }
  std::sort(out.roots.begin(), out.roots.end());
  if (!out.found) {
    double best = infinity;
    for (double r : out.roots) {
      if (is_stable_root(p, load, r, theta_d) && std::abs(r - theta_d) < best) {
        best = std::abs(r - theta_d);
        out.theta = r;
        out.found = true;
        out.stable = true;
      }
    }
  }
  return out;
}

double theta_eq_fast(const PlanarParams& p, const LoadTorque& load, double theta_d) {
  const auto [dlo, dhi] = load.domain();
  const double lo = std::max(dlo, std::min(0.0, theta_d));
  const double hi = std::min(dhi, std::max(0.0, theta_d));
  if (lo <= hi) {
    const double flo = equilibrium_residual(p, load, lo, theta_d);
    const double fhi = equilibrium_residual(p, load, hi, theta_d);
    if (theta_d == 0.0 && flo == 0.0) return 0.0;
    if (flo == 0.0 || fhi == 0.0 || (flo > 0.0) != (fhi > 0.0)) {
      return bisect(p, load, theta_d, lo, hi);
    }
  }
  return solve_theta_eq(p, load, theta_d, 401).theta;
}

AssumptionCheck check_assumptions(const LoadTorque& load, int samples, double tolerance) {
  AssumptionCheck out;
  const auto [dlo, dhi] = load.domain();
  out.theta_min = std::max(dlo, -half_pi);
  out.theta_max = std::min(dhi, half_pi);
  out.tolerance = tolerance;
  const double rigid = load.first_moment() * load.gravity();
  const double scale = rigid > 0.0 ? rigid : 1.0;  // m_L = 0: margins in N m
  std::vector<double> thetas;
  const int n = std::max(samples, 3);
  for (int i = 0; i < n; ++i) {
    thetas.push_back(out.theta_min + (out.theta_max - out.theta_min) * i / (n - 1));
  }
  if (const auto* table = dynamic_cast<const TableLoad*>(&load)) {
    for (double a : table->angles()) {
      if (a >= out.theta_min && a <= out.theta_max) thetas.push_back(a);
    }
  }
  std::sort(thetas.begin(), thetas.end());
  thetas.erase(std::unique(thetas.begin(), thetas.end()), thetas.end());
  out.margin_6_26 = infinity;
  out.margin_6_27 = infinity;
  for (double theta : thetas) {
    if (std::abs(theta) < 1e-9) continue;  // theta = 0 is checked through torque_at_zero
    ++out.samples;
    // r = -tau / (m_L g sin theta): (6.26) and (6.27) together say 0 <= r <= 1.
    const double r = -load.torque(theta) / (scale * std::sin(theta));
    const double m26 = (rigid > 0.0 ? 1.0 : 0.0) - std::abs(r);  // (6.26)
    const double m27 = r;                                        // (6.27), read tau theta <= 0
    if (m26 < out.margin_6_26) {
      out.margin_6_26 = m26;
      out.worst_theta_6_26 = theta;
    }
    if (m27 < out.margin_6_27) {
      out.margin_6_27 = m27;
      out.worst_theta_6_27 = theta;
    }
    if (-theta >= out.theta_min && -theta <= out.theta_max) {
      out.max_odd_defect =
          std::max(out.max_odd_defect, std::abs(load.torque(theta) + load.torque(-theta)) / scale);
    }
  }
  out.torque_at_zero = load.torque(0.0);
  const bool zero_ok = std::abs(out.torque_at_zero) / scale <= tolerance;
  out.holds_6_26 = out.margin_6_26 >= -tolerance && zero_ok;
  out.holds_6_27 = out.margin_6_27 >= -tolerance && zero_ok;
  out.holds = out.holds_6_26 && out.holds_6_27;
  if (out.margin_6_26 <= out.margin_6_27) {
    out.margin = out.margin_6_26;
    out.worst_theta = out.worst_theta_6_26;
  } else {
    out.margin = out.margin_6_27;
    out.worst_theta = out.worst_theta_6_27;
  }
  return out;
}

}  // namespace softdrone
