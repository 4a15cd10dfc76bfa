#include "softdrone/control/planar_quadrotor.hpp"

#include <cmath>
#include <numbers>

namespace softdrone {

PlanarClosedLoop::PlanarClosedLoop(const PlanarParams& params, const LoadTorque& load,
                                   PlanarLoop loop, double theta_d)
    : m_params(params), m_load(load), m_loop(loop), m_theta_d(theta_d) {
  m_params.validate();
  if (loop == PlanarLoop::attitude) require_valid_theta_d(theta_d);
}

PlanarEvaluation PlanarClosedLoop::evaluate(const PlanarState& s) const {
  const PlanarParams& p = m_params;
  PlanarEvaluation out;
  const auto [lo, hi] = m_load.domain();
  if (!(std::abs(s.theta) < std::numbers::pi / 2) || s.theta < lo || s.theta > hi) {
    out.valid = false;  // (6.25) or the load model's range
    return out;
  }
  const double st = std::sin(s.theta);
  const double ct = std::cos(s.theta);
  if (m_loop == PlanarLoop::attitude) {
    out.theta_d = m_theta_d;
  } else {
    // (6.45): f_d = -k_v e_v - m g with g = [0, -g]: f_d = [-a, b].
    const double a = p.k_v * s.evx;
    const double b = p.mass * p.gravity - p.k_v * s.evz;
    if (!(b > 0.0)) {
      out.valid = false;  // f_d would point down: |theta_d| >= pi/2 breaks (6.25)
      return out;
    }
    const double d = a * a + b * b;
    out.fd_norm = std::sqrt(d);
    // (6.47), read as b_z,d = f_d / ||f_d|| = [-sin theta_d, cos theta_d]: sin theta_d =
    // k_v e_vx / ||f_d|| (the thesis prints -k_v e_vz, a typo; (6.57) uses the x component).
    out.theta_d = std::atan2(a, b);
    out.thrust = a * st + b * ct;             // (6.46) f = f_d . b_z
    out.evx_dot = -out.thrust / p.mass * st;  // (6.44) m e_v' = m g + f b_z
    out.evz_dot = -p.gravity + out.thrust / p.mass * ct;
    const double a_dot = p.k_v * out.evx_dot;
    const double b_dot = -p.k_v * out.evz_dot;
    // f' = d/dt(f_d . b_z), with b_z' = -omega b_x.
    const double thrust_dot = a_dot * st + a * ct * s.omega + b_dot * ct - b * st * s.omega;
    // e_v'' = (f'/m) b_z - (f/m) omega b_x.
    const double evx_ddot = -thrust_dot / p.mass * st - out.thrust / p.mass * s.omega * ct;
    const double evz_ddot = thrust_dot / p.mass * ct - out.thrust / p.mass * s.omega * st;
    const double a_ddot = p.k_v * evx_ddot;
    const double b_ddot = -p.k_v * evz_ddot;
    const double n = b * a_dot - a * b_dot;  // theta_d' = n / d
    const double d_dot = 2.0 * (a * a_dot + b * b_dot);
    out.theta_d_dot = n / d;
    out.theta_d_ddot = (b * a_ddot - a * b_ddot) / d - n * d_dot / (d * d);
  }
  out.e_r = std::sin(s.theta - out.theta_d);  // (6.22)
  out.e_omega = s.omega - out.theta_d_dot;
  out.control_torque =
      -p.k_r * out.e_r - p.k_omega * out.e_omega + p.inertia * out.theta_d_ddot;  // (6.31)
  out.load_torque = m_load.torque(s.theta);
  out.omega_dot = (out.control_torque + out.load_torque) / p.inertia;  // (6.30)
  return out;
}

double PlanarClosedLoop::v_theta(const PlanarState& s, const PlanarEvaluation& e) const {
  const PlanarParams& p = m_params;
  return 0.5 * p.inertia * e.e_omega * e.e_omega + p.k_r * (1.0 - std::cos(s.theta - e.theta_d)) +
         m_load.energy(s.theta);  // (6.33)
}

double PlanarClosedLoop::v_v(const PlanarState& s) const {
  return 0.5 * m_params.mass * (s.evx * s.evx + s.evz * s.evz);
}

double PlanarClosedLoop::v_vz(const PlanarState& s) const {
  return 0.5 * m_params.mass * s.evz * s.evz;
}

double velocity_error_for_theta_d(const PlanarParams& p, double theta_d) {
  require_valid_theta_d(theta_d);
  return p.mass * p.gravity * std::tan(theta_d) / p.k_v;
}

}  // namespace softdrone
