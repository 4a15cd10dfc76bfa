#include "softdrone/control/geometric_controller.hpp"

#include "softdrone/control/so3.hpp"

namespace softdrone {

GeometricController::GeometricController(const RigidBodyParams& model, const GeometricGains& gains)
    : m_model(model), m_gains(gains) {}

ControlOutput GeometricController::compute(const RigidBodyState& s, const FlatReference& ref,
                                           const ControlBias& bias) const {
  const double scale = m_gains.scale_with_mass ? m_model.mass : 1.0;
  return compute_with(s, ref, bias, scale * m_gains.k_p, scale * m_gains.k_v, m_gains.k_r,
                      m_gains.k_omega);
}

ControlOutput GeometricController::feedforward(const RigidBodyState& s,
                                               const FlatReference& ref) const {
  return compute_with(s, ref, {}, 0.0, 0.0, 0.0, 0.0);
}

ControlOutput GeometricController::compute_with(const RigidBodyState& s, const FlatReference& ref,
                                                const ControlBias& bias, double k_p, double k_v,
                                                double k_r, double k_omega) const {
  const double m = m_model.mass;
  const Eigen::Matrix3d& j = m_model.inertia;
  const Eigen::Vector3d& g = m_model.gravity;
  const Eigen::Matrix3d& r = s.rotation;
  const Eigen::Vector3d b3 = r.col(2);
  const Eigen::Vector3d& w = s.angular_velocity;
  ControlOutput out;
  out.e_p = s.position - ref.position;  // (2.18)
  out.e_v = s.velocity - ref.velocity;
  // (2.19): f = -b3^T (k_p e_p + k_v e_v + m g - m p''_d) = F . b3.
  VectorJet force;
  force.value = -k_p * out.e_p - k_v * out.e_v - m * g + m * ref.acceleration + bias.force.value;
  out.thrust = force.value.dot(b3);
  // Derivatives of F from the model: p'' = g + f b3 / m, p''' = (f' b3 + f b3') / m.
  const Eigen::Vector3d db3 = r * hat(w) * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d accel = bias.measured_acceleration
                                    ? *bias.measured_acceleration
                                    : Eigen::Vector3d(g + (out.thrust * b3 - bias.force.value) / m);
  const Eigen::Vector3d e_a = accel - ref.acceleration;
  force.d1 = -k_p * out.e_v - k_v * e_a + m * ref.jerk + bias.force.d1;
  const double dthrust = force.d1.dot(b3) + force.value.dot(db3);
  const Eigen::Vector3d e_j = (dthrust * b3 + out.thrust * db3) / m - ref.jerk;
  force.d2 = -k_p * e_a - k_v * e_j + m * ref.snap + bias.force.d2;
  if (force.value.norm() < 1e-9) force.value = 1e-9 * b3;  // free fall commanded: keep b3
  VectorJet heading = ref.heading;
  if (force.value.normalized().cross(heading.value).norm() < 1e-6) {
    heading = {r.col(0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // b1d || b3d
  }
  out.desired = attitude_from_force(force, heading);
  const Eigen::Matrix3d& rd = out.desired.rotation;
  out.e_r = rotation_error(r, rd);
  const Eigen::Vector3d wd_body = r.transpose() * rd * out.desired.angular_velocity;
  out.e_omega = w - wd_body;
  // (2.20)-(2.21)
  out.torque = -k_r * out.e_r - k_omega * out.e_omega + w.cross(j * w) -
               j * (hat(w) * wd_body - r.transpose() * rd * out.desired.angular_acceleration) +
               bias.torque;
  return out;
}

}  // namespace softdrone
