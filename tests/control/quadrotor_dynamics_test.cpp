#include "softdrone/control/quadrotor_dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "softdrone/control/so3.hpp"

namespace softdrone {
namespace {

TEST(QuadrotorDynamics, TorqueFreeTumblingConservesEnergyAndMomentum) {
  RigidBodyParams p;
  p.gravity.setZero();
  RigidBodyState s;
  s.angular_velocity = {1.0, 0.2, 3.0};  // near the unstable intermediate axis mix
  BodyInputs u;
  auto energy = [&](const RigidBodyState& x) {
    return 0.5 * x.angular_velocity.dot(p.inertia * x.angular_velocity);
  };
  auto momentum = [&](const RigidBodyState& x) {
    return Eigen::Vector3d(x.rotation * p.inertia * x.angular_velocity);
  };
  const double e0 = energy(s);
  const Eigen::Vector3d h0 = momentum(s);
  for (int i = 0; i < 5000; ++i) s = rk4_step(p, s, u, 1e-3);
  EXPECT_NEAR(energy(s), e0, 1e-9 * e0);
  EXPECT_LT((momentum(s) - h0).norm(), 1e-8 * h0.norm());
  EXPECT_LT((s.rotation.transpose() * s.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-13);
}

TEST(QuadrotorDynamics, HoverThrustHoldsAndFreeFallIsExact) {
  RigidBodyParams p;
  RigidBodyState s;
  BodyInputs u;
  u.thrust = p.mass * 9.81;
  RigidBodyState h = s;
  for (int i = 0; i < 1000; ++i) h = rk4_step(p, h, u, 1e-3);
  EXPECT_LT(h.position.norm(), 1e-12);
  u.thrust = 0.0;
  RigidBodyState f = s;
  for (int i = 0; i < 1000; ++i) f = rk4_step(p, f, u, 1e-3);
  EXPECT_NEAR(f.position.z(), -0.5 * 9.81, 1e-10);  // RK4 is exact for quadratics
}

TEST(QuadrotorDynamics, DragDecaysVelocityExponentially) {
  RigidBodyParams p;
  p.gravity.setZero();
  p.drag = 0.3;
  RigidBodyState s;
  s.velocity = {1.0, 0.0, 0.0};
  for (int i = 0; i < 1000; ++i) s = rk4_step(p, s, BodyInputs{}, 1e-3);
  EXPECT_NEAR(s.velocity.x(), std::exp(-0.3), 1e-10);
}

}  // namespace
}  // namespace softdrone
