#pragma once
// Closed-form quantities of Theorem 2 (thesis Sec. 2.3.2, proof in App. 6.2) for the planar
// quadrotor with a load: the constant eta, the equilibrium angle theta_eq of (6.35) and its
// bounds (6.39), the equilibrium rotation error bound (6.42)-(6.43) and the velocity
// thresholds (6.61), (6.62), (6.67); plus the check of the load assumptions (6.26)-(6.27).
#include <limits>
#include <string>
#include <vector>

#include "softdrone/control/load_torque.hpp"

namespace softdrone {

// Gains and plant of the planar closed loop (SI units). k_x = 0 and p_d'' = 0 (Theorem 2).
struct PlanarParams {
  double k_v = 5.6;       // N s/m, velocity gain (6.45)
  double k_r = 8.81;      // N m, attitude gain (6.31)
  double k_omega = 2.54;  // N m s, angular rate gain (6.31)
  double mass = 1.0;      // kg, quadrotor + gripper
  double inertia = 0.08;  // kg m^2, pitch moment of inertia J
  double m_L = 0.02;      // kg m, load first moment of mass (Theorem 2)
  double gravity = standard_gravity;
  // Throws InputError naming the first field out of range (gains, mass, inertia, gravity in
  // (0, inf); m_L in [0, inf)).
  void validate() const;
};

// Throws InputError unless |theta_d| < pi/2 (6.25).
void require_valid_theta_d(double theta_d, const std::string& field = "theta_d");

double load_ratio(const PlanarParams& p);  // m_L g / k_r
double eta(const PlanarParams& p);         // after (6.41)

// Bounds on |theta_eq| from (6.39): lower = |atan(sin th_d / (m_L g/k_r + cos th_d))|,
// upper = |theta_d|.
struct ThetaEqBounds {
  double lower = 0.0;
  double upper = 0.0;
};
ThetaEqBounds theta_eq_bounds(const PlanarParams& p, double theta_d);

// |e_r(theta_eq)| <= eta |sin theta_d| (last line of (6.42)); the tight variant is the line
// before it, m_L g/k_r |sin th_d| / sqrt((m_L g/k_r)^2 + 2 m_L g/k_r cos th_d + 1), attained by
// the rigid load.
double er_eq_bound(const PlanarParams& p, double theta_d);
double er_eq_bound_tight(const PlanarParams& p, double theta_d);

// Velocity thresholds as functions of |e_vx| (m/s) and |s_dtheta| = |sin(theta - theta_eq)|.
// Each returns +inf where its denominator is not positive (the bound says nothing there).
double ev_stable(const PlanarParams& p, double evx, double s_dtheta);   // (6.61)
double evx_stable(const PlanarParams& p, double s_dtheta);              // (6.62)
double evz_stable(const PlanarParams& p, double evx, double s_dtheta);  // (6.67)

// The roots of (6.35), tau(theta) = k_r sin(theta - theta_d), and the one the attitude loop
// settles to.
struct ThetaEqResult {
  bool found = false;
  double theta = std::numeric_limits<double>::quiet_NaN();
  bool in_theorem_interval = false;  // between 0 and theta_d, as (6.36)-(6.39) assert
  bool stable = false;               // d/dtheta (tau - k_r e_r) < 0: a restoring equilibrium
  std::vector<double> roots;         // all roots found in the load's domain
};
// Looks first in [0, theta_d] (bisection to machine precision), then scans the load's domain
// (SCAN_POINTS samples) and takes the stable root nearest theta_d.
ThetaEqResult solve_theta_eq(const PlanarParams& p, const LoadTorque& load, double theta_d,
                             int scan_points = 2001);
// Only the bisection in the theorem interval (fast path for the simulation's per-sample
// checks); falls back to solve_theta_eq when the endpoints do not bracket a root.
double theta_eq_fast(const PlanarParams& p, const LoadTorque& load, double theta_d);

// Check of (6.26) |tau| <= m_L g |sin theta| and (6.27) sgn tau = -sgn theta over the load's
// domain within [-pi/2, pi/2] (SAMPLES angles plus a table's own angles). With the softness
// ratio r(theta) = -tau / (m_L g sin theta), the two say 0 <= r <= 1 for theta != 0, and
// tau(0) = 0. margin_6_26 = min (1 - |r|), margin_6_27 = min r (dimensionless; a scaled load
// soft:S has margins 1 - S and S). (6.27) is read non-strictly (tau theta <= 0) so that S = 0
// (no torque) passes, as the thesis intends. A margin below -TOLERANCE, or |tau(0)| / (m_L g)
// above TOLERANCE, is a violation. With m_L = 0 the margins are in N m and (6.26) needs tau = 0.
struct AssumptionCheck {
  bool holds = false;
  bool holds_6_26 = false;
  bool holds_6_27 = false;
  double margin = 0.0;  // min of both margins
  double worst_theta = 0.0;
  double margin_6_26 = 0.0;
  double worst_theta_6_26 = 0.0;
  double margin_6_27 = 0.0;
  double worst_theta_6_27 = 0.0;
  double torque_at_zero = 0.0;  // N m; must vanish for a symmetric load
  double max_odd_defect = 0.0;  // max |tau(theta) + tau(-theta)| / (m_L g)
  double theta_min = 0.0;       // the range checked
  double theta_max = 0.0;
  int samples = 0;
  double tolerance = 0.0;
};
AssumptionCheck check_assumptions(const LoadTorque& load, int samples = 721,
                                  double tolerance = 1e-9);

}  // namespace softdrone
