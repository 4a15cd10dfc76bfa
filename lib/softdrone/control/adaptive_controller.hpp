#pragma once
// The geometric adaptive controller in the spirit of Goodarzi, Lee & Lee 2015 (thesis Sec.
// 4.1.2, ref. [19]): unknown constant disturbances Delta_f (force, world) and Delta_tau (torque,
// body) in m p'' = m g + f b3 + Delta_f, J Omega' = ... + tau + Delta_tau are estimated and
// cancelled. With theta = Delta - estimate, the Lyapunov terms (e_v + c_f e_p).theta_f and
// (e_Omega + c_tau e_R).theta_tau are cancelled by the adaptation laws
//   d/dt est_f = gamma_f (e_v + c_f e_p),   d/dt est_tau = gamma_tau (e_Omega + c_tau e_R),
// each projected onto a ball of radius bound (the projection operator of the paper, simplified
// to a ball). Defaults: the thesis' gamma_f = gamma_tau = 10, k_af = k_atau = 2 (Sec. 4.2).
#include "softdrone/control/geometric_controller.hpp"

namespace softdrone {

struct AdaptiveGains {
  double gamma_f = 10.0;    // 1/(kg s) style rate of the force estimate
  double gamma_tau = 10.0;  // rate of the torque estimate
  double c_f = 2.0;         // k_af: weight of e_p in the force law (1/s)
  double c_tau = 2.0;       // k_atau: weight of e_R in the torque law (1/s)
  double bound_f = 20.0;    // N, radius of the force estimate's ball
  double bound_tau = 2.0;   // N m, radius of the torque estimate's ball
};

class AdaptiveGeometricController {
 public:
  AdaptiveGeometricController(const RigidBodyParams& model, const GeometricGains& gains,
                              const AdaptiveGains& adaptive);

  // The control with the current estimates subtracted (they cancel the disturbances).
  ControlOutput compute(const RigidBodyState& state, const FlatReference& reference,
                        const std::optional<Eigen::Vector3d>& measured_acceleration = {}) const;
  // Advances the estimates over DT with the errors of OUT (explicit Euler at the control rate).
  void adapt(const ControlOutput& out, double dt);

  const Eigen::Vector3d& force_estimate() const { return m_force; }
  const Eigen::Vector3d& torque_estimate() const { return m_torque; }
  const GeometricController& base() const { return m_base; }

 private:
  GeometricController m_base;
  AdaptiveGains m_adaptive;
  Eigen::Vector3d m_force = Eigen::Vector3d::Zero();
  Eigen::Vector3d m_torque = Eigen::Vector3d::Zero();
};

}  // namespace softdrone
