#include "softdrone/trajectory/flatness.hpp"

namespace softdrone {

VectorJet normalized_jet(const VectorJet& v) {
  // u = v/n, n' = u.v', u' = (v' - u n')/n, n'' = u'.v' + u.v'', u'' = (v'' - 2 u' n' - u n'')/n.
  const double n = v.value.norm();
  VectorJet u;
  u.value = v.value / n;
  const double n1 = u.value.dot(v.d1);
  u.d1 = (v.d1 - u.value * n1) / n;
  const double n2 = u.d1.dot(v.d1) + u.value.dot(v.d2);
  u.d2 = (v.d2 - 2.0 * u.d1 * n1 - u.value * n2) / n;
  return u;
}

namespace {
VectorJet cross_jet(const VectorJet& a, const VectorJet& b) {
  VectorJet c;
  c.value = a.value.cross(b.value);
  c.d1 = a.d1.cross(b.value) + a.value.cross(b.d1);
  c.d2 = a.d2.cross(b.value) + 2.0 * a.d1.cross(b.d1) + a.value.cross(b.d2);
  return c;
}
}  // namespace

AttitudeReference attitude_from_force(const VectorJet& force, const VectorJet& heading) {
  const VectorJet b3 = normalized_jet(force);
  const VectorJet b2 = normalized_jet(cross_jet(b3, heading));
  const VectorJet b1 = cross_jet(b2, b3);
  Eigen::Matrix3d r, r1, r2;
  r << b1.value, b2.value, b3.value;
  r1 << b1.d1, b2.d1, b3.d1;
  r2 << b1.d2, b2.d2, b3.d2;
  AttitudeReference out;
  out.rotation = r;
  out.angular_velocity = vee(r.transpose() * r1);
  const Eigen::Matrix3d w = hat(out.angular_velocity);
  out.angular_acceleration = vee(r.transpose() * r2 - w * w);
  out.thrust = force.value.norm();
  return out;
}

VectorJet heading_from_yaw(double yaw, double yaw_rate, double yaw_acceleration) {
  const Eigen::Vector3d c(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d s(-std::sin(yaw), std::cos(yaw), 0.0);
  VectorJet h;
  h.value = c;
  h.d1 = yaw_rate * s;
  h.d2 = yaw_acceleration * s - yaw_rate * yaw_rate * c;
  return h;
}

AttitudeReference flat_attitude(double mass, const Eigen::Vector3d& gravity,
                                const Eigen::Vector3d& accel, const Eigen::Vector3d& jerk,
                                const Eigen::Vector3d& snap, const VectorJet& heading) {
  // (2.17) at the nominal: m p'' = m g + f b3, so f b3 = m (p'' - g).
  VectorJet force;
  force.value = mass * (accel - gravity);
  force.d1 = mass * jerk;
  force.d2 = mass * snap;
  return attitude_from_force(force, heading);
}

}  // namespace softdrone
