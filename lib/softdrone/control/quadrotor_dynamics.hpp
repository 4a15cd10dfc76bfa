#pragma once
// Rigid-body dynamics of the quadrotor base on SE(3), thesis (2.17) (world z up):
//   m p'' = m g + f R e3 - c_d p' + F_ext,   R' = R hat(Omega),
//   J Omega' = -Omega x J Omega + tau + tau_ext.
// Integrated by classical RK4 on (p, v, R, Omega) with the rotation re-orthonormalised (polar
// factor) after every step, so R stays on SO(3) to round-off.
#include <functional>

#include <Eigen/Core>

namespace softdrone {

struct RigidBodyState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();          // p (m, world)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // p' (m/s, world)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();      // R, body to world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // Omega (rad/s, body)
};

struct RigidBodyParams {
  double mass = 1.0;  // kg (thesis Sec. 4.1.1)
  Eigen::Matrix3d inertia = Eigen::Vector3d(0.08, 0.08, 0.14).asDiagonal();  // kg m^2, body
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);                // m/s^2
  double drag = 0.0;  // linear body drag on the centre of mass, F = -drag p' (N s/m)
};

// Inputs held constant over one step: thrust f (N, along b3), torque tau (N m, body), and an
// external wrench (force in the world frame, torque in the body frame).
struct BodyInputs {
  double thrust = 0.0;
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  Eigen::Vector3d external_force = Eigen::Vector3d::Zero();
  Eigen::Vector3d external_torque = Eigen::Vector3d::Zero();
};

struct StateRate {
  Eigen::Vector3d velocity;
  Eigen::Vector3d acceleration;
  Eigen::Matrix3d rotation_rate;
  Eigen::Vector3d angular_acceleration;
};

// The right-hand side of (2.17).
StateRate rigid_body_rate(const RigidBodyParams& params, const RigidBodyState& s,
                          const BodyInputs& u);

// One RK4 step of length DT with inputs U, followed by re-orthonormalisation of R.
RigidBodyState rk4_step(const RigidBodyParams& params, const RigidBodyState& s, const BodyInputs& u,
                        double dt);

// The same step for a rate that depends on time and state (e.g. control inside every stage),
// from time T; LAST_STAGE, if given, receives the fourth stage's rate.
using TimedRate = std::function<StateRate(double t, const RigidBodyState& s)>;
RigidBodyState rk4_step(const TimedRate& rate, double t, const RigidBodyState& s, double dt,
                        StateRate* last_stage = nullptr);

}  // namespace softdrone
