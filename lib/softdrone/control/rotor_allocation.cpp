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
  // yaw (the weakest axis, c_tf << d), then the collective thrust. Each differential is scaled
  // down only as far as needed for its spread to fit in [min_force, max_force], then the
  // collective is moved as little as possible to bring all four into range.
  const double span = c.max_force - c.min_force;
  if (spread(rp) > span) rp *= span / spread(rp);
  double alpha = 1.0;
  if (spread(rp + yaw) > span) {
    double lo = 0.0, hi = 1.0;  // spread(rp + alpha yaw) is convex in alpha, <= span at 0
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      (spread(rp + mid * yaw) > span ? hi : lo) = mid;
    }
    alpha = lo;
  }
  const Eigen::Vector4d d = rp + alpha * yaw;
  const double collective = std::clamp(a, c.min_force - d.minCoeff(), c.max_force - d.maxCoeff());
  for (int i = 0; i < 4; ++i) {
    out.forces(i) = std::clamp(collective + d(i), c.min_force, c.max_force);
  }
  const Eigen::Vector4d w = rotor_mixer(c) * out.forces;
  out.thrust = w(0);
  out.torque = w.tail<3>();
  return out;
}

}  // namespace softdrone
