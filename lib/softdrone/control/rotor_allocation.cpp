#include "softdrone/control/rotor_allocation.hpp"

#include <algorithm>

namespace softdrone {

Eigen::Matrix4d rotor_mixer(const RotorConfig& c) {
  const double d = c.arm_length, k = c.torque_coefficient;
  Eigen::Matrix4d m;
  m << 1, 1, 1, 1,  //
      0, d, 0, -d,  //
      -d, 0, d, 0,  //
      -k, k, -k, k;
  return m;
}

namespace {
double spread(const Eigen::Vector4d& v) {
  return v.maxCoeff() - v.minCoeff();
}
}  // namespace

RotorCommand allocate_rotors(const RotorConfig& c, double thrust, const Eigen::Vector3d& torque) {
  const double a = 0.25 * thrust, bx = torque.x() / (2.0 * c.arm_length),
               by = torque.y() / (2.0 * c.arm_length),
               bz = torque.z() / (4.0 * c.torque_coefficient);
  // Exact inverse: collective a plus the roll/pitch and yaw differentials.
  Eigen::Vector4d rp(-by, bx, by, -bx);
  const Eigen::Vector4d yaw(-bz, bz, -bz, bz);
  RotorCommand out;
  for (int i = 0; i < 4; ++i) {
    const double f = a + rp(i) + yaw(i);
    if (f < c.min_force || f > c.max_force) ++out.saturated;
  }
  if (out.saturated == 0 || !c.enforce_limits) {
    out.forces = Eigen::Vector4d::Constant(a) + rp + yaw;
    out.thrust = thrust;
    out.torque = torque;
    return out;
  }
  // Priorities when the command does not fit: roll/pitch torque (the attitude loop) first, then
  // the collective thrust, then yaw (the weakest axis, c_tf << d: a yaw differential large
  // enough to saturate a rotor would otherwise be paid for by a thrust surge; multirotor
  // autopilots give up yaw first too). Roll/pitch is scaled down only if its spread exceeds
  // [min_force, max_force]; the collective moves only as far as roll/pitch needs; the yaw
  // differential keeps the largest share that fits around them.
  const double span = c.max_force - c.min_force;
  if (spread(rp) > span) rp *= span / spread(rp);
  const double collective = std::clamp(a, c.min_force - rp.minCoeff(), c.max_force - rp.maxCoeff());
  double alpha = 1.0;
  for (int i = 0; i < 4; ++i) {
    const double base = collective + rp(i);
    if (yaw(i) > 0.0 && base + yaw(i) > c.max_force) {
      alpha = std::min(alpha, (c.max_force - base) / yaw(i));
    }
    if (yaw(i) < 0.0 && base + yaw(i) < c.min_force) {
      alpha = std::min(alpha, (c.min_force - base) / yaw(i));
    }
  }
  alpha = std::max(alpha, 0.0);
  const Eigen::Vector4d d = rp + alpha * yaw;
  for (int i = 0; i < 4; ++i) {
    out.forces(i) = std::clamp(collective + d(i), c.min_force, c.max_force);
  }
  const Eigen::Vector4d w = rotor_mixer(c) * out.forces;
  out.thrust = w(0);
  out.torque = w.tail<3>();
  return out;
}

}  // namespace softdrone
