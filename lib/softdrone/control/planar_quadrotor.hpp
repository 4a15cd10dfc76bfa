#pragma once
// The planar (x-z) quadrotor of thesis App. 6.2 under the geometric controller restricted to the
// plane, with k_x = 0 and p_d'' = 0: desired force (6.45), thrust (6.46), desired angle (6.47),
// attitude law (6.31), attitude dynamics (6.30) with a load torque, velocity dynamics (6.44).
// The state is (theta, omega = theta', e_vx, e_vz); the desired velocity is constant, so the
// velocity error obeys m e_v' = m g + f b_z.
#include "softdrone/control/load_torque.hpp"
#include "softdrone/control/theorem2_bounds.hpp"

namespace softdrone {

enum class PlanarLoop {
  attitude,  // theta_d fixed (theta_d' = theta_d'' = 0), velocity not integrated: (6.32)
  coupled,   // theta_d from the velocity error through (6.45)-(6.47)
};

struct PlanarState {
  double theta = 0.0;  // rad, pitch; b_z = [-sin theta, cos theta] (6.24)
  double omega = 0.0;  // rad/s
  double evx = 0.0;    // m/s, horizontal velocity error (6.23)
  double evz = 0.0;    // m/s, vertical velocity error
};

// Everything the controller and the dynamics compute at one state.
struct PlanarEvaluation {
  double theta_d = 0.0;         // rad (6.47)
  double theta_d_dot = 0.0;     // rad/s, analytic derivative along the flow
  double theta_d_ddot = 0.0;    // rad/s^2, feed-forward of (6.31)
  double e_r = 0.0;             // sin(theta - theta_d) (6.22)
  double e_omega = 0.0;         // theta' - theta_d' (6.22)
  double fd_norm = 0.0;         // ||f_d||, N (6.45)
  double thrust = 0.0;          // f = f_d . b_z, N (6.46)
  double control_torque = 0.0;  // tau, N m (6.31)
  double load_torque = 0.0;     // tau_load(theta), N m
  double omega_dot = 0.0;       // (6.30)
  double evx_dot = 0.0;         // (6.44)
  double evz_dot = 0.0;
  bool valid = true;  // false when |theta| >= pi/2, f_d points down, or theta leaves the load
};

class PlanarClosedLoop {
 public:
  // THETA_D is the fixed desired angle of the attitude loop (ignored when coupled).
  // Throws InputError for invalid parameters or |theta_d| >= pi/2. LOAD must outlive this.
  PlanarClosedLoop(const PlanarParams& params, const LoadTorque& load, PlanarLoop loop,
                   double theta_d = 0.0);

  PlanarEvaluation evaluate(const PlanarState& s) const;
  // V_theta (6.33) = J/2 e_Omega^2 + k_r (1 - cos(theta - theta_d)) + E_load(theta).
  double v_theta(const PlanarState& s, const PlanarEvaluation& e) const;
  double v_v(const PlanarState& s) const;   // (6.53) m/2 ||e_v||^2
  double v_vz(const PlanarState& s) const;  // (6.64) m/2 e_vz^2

  const PlanarParams& params() const { return m_params; }
  const LoadTorque& load() const { return m_load; }
  PlanarLoop loop() const { return m_loop; }
  double fixed_theta_d() const { return m_theta_d; }

 private:
  PlanarParams m_params;
  const LoadTorque& m_load;
  PlanarLoop m_loop;
  double m_theta_d;
};

// The initial velocity error that makes the coupled loop's theta_d(0) equal THETA_D with
// e_vz = 0: e_vx = m g tan(theta_d) / k_v (inverts (6.45)-(6.47)).
double velocity_error_for_theta_d(const PlanarParams& p, double theta_d);

}  // namespace softdrone
