#include "softdrone/control/quadrotor_dynamics.hpp"

#include <Eigen/LU>

#include "softdrone/control/so3.hpp"

namespace softdrone {

StateRate rigid_body_rate(const RigidBodyParams& params, const RigidBodyState& s,
                          const BodyInputs& u) {
  StateRate r;
  r.velocity = s.velocity;
  // (2.17) with drag and the external (load, disturbance) wrench.
  r.acceleration =
      params.gravity +
      (u.thrust * s.rotation.col(2) - params.drag * s.velocity + u.external_force) / params.mass;
  r.rotation_rate = s.rotation * hat(s.angular_velocity);
  const Eigen::Vector3d w = s.angular_velocity;
  r.angular_acceleration =
      params.inertia.inverse() * (-w.cross(params.inertia * w) + u.torque + u.external_torque);
  return r;
}

namespace {
RigidBodyState advance(const RigidBodyState& s, const StateRate& r, double h) {
  RigidBodyState out;
  out.position = s.position + h * r.velocity;
  out.velocity = s.velocity + h * r.acceleration;
  out.rotation = s.rotation + h * r.rotation_rate;
  out.angular_velocity = s.angular_velocity + h * r.angular_acceleration;
  return out;
}
}  // namespace

RigidBodyState rk4_step(const TimedRate& rate, double t, const RigidBodyState& s, double dt,
                        StateRate* last_stage) {
  const StateRate k1 = rate(t, s);
  const StateRate k2 = rate(t + 0.5 * dt, advance(s, k1, 0.5 * dt));
  const StateRate k3 = rate(t + 0.5 * dt, advance(s, k2, 0.5 * dt));
  const StateRate k4 = rate(t + dt, advance(s, k3, dt));
  RigidBodyState out;
  out.position =
      s.position + dt / 6.0 * (k1.velocity + 2 * k2.velocity + 2 * k3.velocity + k4.velocity);
  out.velocity =
      s.velocity +
      dt / 6.0 * (k1.acceleration + 2 * k2.acceleration + 2 * k3.acceleration + k4.acceleration);
  out.rotation = orthonormalize(s.rotation + dt / 6.0 *
                                                 (k1.rotation_rate + 2 * k2.rotation_rate +
                                                  2 * k3.rotation_rate + k4.rotation_rate));
  out.angular_velocity =
      s.angular_velocity + dt / 6.0 *
                               (k1.angular_acceleration + 2 * k2.angular_acceleration +
                                2 * k3.angular_acceleration + k4.angular_acceleration);
  if (last_stage) *last_stage = k4;
  return out;
}

RigidBodyState rk4_step(const RigidBodyParams& params, const RigidBodyState& s, const BodyInputs& u,
                        double dt) {
  return rk4_step([&](double, const RigidBodyState& x) { return rigid_body_rate(params, x, u); },
                  0.0, s, dt);
}

}  // namespace softdrone
