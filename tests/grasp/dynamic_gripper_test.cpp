// The dynamic gripper: the pins' reaction on an accelerating base against m (g + a), and two
// tendon-driven box fingers closing on a sphere on the ground and lifting it with the base.
#include <gtest/gtest.h>

#include <cmath>

#include "grasp_test_util.hpp"

namespace softdrone {
namespace {

using test::hovering_at;
using test::kFingerLength;
using test::kFingerWidth;
using test::sphere;
using test::two_finger_scene;

TEST(DynamicGripper, PinsCarryTheFingersWeightPlusTheirInertiaOnAnAcceleratingBase) {
  const FemScene scene = two_finger_scene();
  DynamicGripperOptions options;
  options.integration.rayleigh_mass = 30.0;  // settle the ringing of the start
  const Eigen::Isometry3d object_far(Eigen::Translation3d(1.0, 0.0, 0.031));
  DynamicGripper gripper(scene, Eigen::Isometry3d::Identity(), sphere(0.03, 500.0), object_far,
                         options);
  const double z0 = 0.5, a = 2.0;
  ASSERT_TRUE(gripper.initialise(0.0, hovering_at(z0), scene.rest_lengths).converged());
  Eigen::Vector3d force, torque;
  gripper.pin_wrench(force, torque);
  const double m = gripper.fingers_mass();
  EXPECT_NEAR(m, 2 * 1000.0 * kFingerWidth * kFingerWidth * kFingerLength, 1e-12);
  // At rest the pins hold the weight (the force on the base pulls it down).
  EXPECT_NEAR(force.z(), -m * 9.81, 1e-6 * m * 9.81);
  EXPECT_LT(force.head<2>().norm(), 1e-6 * m * 9.81);
  EXPECT_LT(torque.norm(), 1e-4 * m * 9.81 * 0.1);  // mirrored fingers
  // The base accelerates upwards at a: after the start's transient the pins pull the fingers
  // along with m (g + a): backward Euler's momentum balance M (v_n+1 - v_n) / h = F_n+1 - m g
  // makes the mean of the end-of-step forces exact (one step per tick) up to the ringing left.
  RigidBodyState base = hovering_at(z0);
  const double control_period = options.time_step;
  double pulled = 0.0;
  for (int k = 1; k <= 80; ++k) {
    const double t = k * control_period;
    base.position.z() = z0 + 0.5 * a * t * t;
    base.velocity.z() = a * t;
    const GripperAdvance step = gripper.advance_to(t, base, {});
    ASSERT_TRUE(step.converged) << "tick " << k << ": " << step.failure;
    gripper.pin_wrench(force, torque);
    if (k > 40) pulled -= force.z() / 40.0;
  }
  EXPECT_NEAR(pulled / (m * (9.81 + a)), 1.0, 0.01) << pulled;
}

TEST(DynamicGripper, TwoTendonFingersCloseOnASphereAndLiftItOffTheGround) {
  const FemScene scene = two_finger_scene();
  DynamicGripperOptions options;
  options.integration.rayleigh_mass = 5.0;
  options.finger_object.friction = 0.8;
  const double radius = 0.025;
  const Eigen::Isometry3d on_ground(Eigen::Translation3d(0.0, 0.0, radius + 0.5e-3));
  DynamicGripper gripper(scene, Eigen::Isometry3d::Identity(), sphere(radius, 300.0), on_ground,
                         options);
  // Fingertips 8 mm above the ground, below the sphere's equator.
  const double z0 = kFingerLength + 0.008;
  ASSERT_TRUE(gripper.initialise(0.0, hovering_at(z0), scene.rest_lengths).converged());
  // Close over 0.3 s (the flexors pulled by 3 cm), hold, then lift by 6 cm over 0.4 s.
  const auto schedule = [&](double t) {
    const double pull = 0.03 * std::min(1.0, t / 0.3);
    return Eigen::VectorXd::Constant(1, kFingerLength - pull);
  };
  RigidBodyState base = hovering_at(z0);
  double largest_force = 0.0;
  for (int k = 1; k <= 100; ++k) {
    const double t = 0.01 * k;
    const double lift = t < 0.5 ? 0.0 : 0.06 * std::min(1.0, (t - 0.5) / 0.4);
    base.position.z() = z0 + lift;
    const GripperAdvance step = gripper.advance_to(t, base, schedule);
    ASSERT_TRUE(step.converged) << "t = " << t << ": " << step.failure;
    const WorldContactReport c = gripper.contact_report();
    ASSERT_GT(c.min_object_gap, 0.0);
    ASSERT_GT(c.min_ground_gap, 0.0);
    largest_force = std::max(largest_force, c.max_contact_force);
  }
  const Eigen::Isometry3d pose = gripper.object_pose();
  EXPECT_GT(pose.translation().z() - on_ground.translation().z(), 0.04)
      << "object at " << pose.translation().transpose();
  EXPECT_GT(gripper.contact_report().object_contacts, 0);
  EXPECT_LT(pose.translation().head<2>().norm(), 0.01);  // held between the fingers
  EXPECT_GT(largest_force, 0.0);
}

}  // namespace
}  // namespace softdrone
