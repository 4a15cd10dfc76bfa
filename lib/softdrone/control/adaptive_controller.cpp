#include "softdrone/control/adaptive_controller.hpp"

namespace softdrone {
namespace {
Eigen::Vector3d project(const Eigen::Vector3d& v, double bound) {
  const double n = v.norm();
  return n > bound ? Eigen::Vector3d(v * (bound / n)) : v;
}
}  // namespace

AdaptiveGeometricController::AdaptiveGeometricController(const RigidBodyParams& model,
                                                         const GeometricGains& gains,
                                                         const AdaptiveGains& adaptive)
    : m_base(model, gains), m_adaptive(adaptive) {}

ControlOutput AdaptiveGeometricController::compute(
    const RigidBodyState& state, const FlatReference& reference,
    const std::optional<Eigen::Vector3d>& measured_acceleration) const {
  ControlBias bias;
  bias.measured_acceleration = measured_acceleration;
  bias.force.value = -m_force;
  bias.torque = -m_torque;
  return m_base.compute(state, reference, bias);
}

void AdaptiveGeometricController::adapt(const ControlOutput& out, double dt) {
  m_force = project(m_force + dt * m_adaptive.gamma_f * (out.e_v + m_adaptive.c_f * out.e_p),
                    m_adaptive.bound_f);
  m_torque =
      project(m_torque + dt * m_adaptive.gamma_tau * (out.e_omega + m_adaptive.c_tau * out.e_r),
              m_adaptive.bound_tau);
}

}  // namespace softdrone
