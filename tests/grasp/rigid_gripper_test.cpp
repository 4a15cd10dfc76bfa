// The rigid hinged comparator on the two-finger fixture: the opposing fingers share one hinge
// whose inertia is the box's about its top edge; its servo holds a commanded angle against
// gravity with the torque of the fingers' weight and the drone carries their weight; closing on
// a sphere the servo stalls at its torque with the fingers outside it; rising fast it carries
// the sphere it holds through the frames' jumps; and a whole trial with it grasps and lifts the
// sphere.
#include <gtest/gtest.h>

#include <cmath>

#include "grasp_test_util.hpp"
#include "softdrone/grasp/grasp_trial.hpp"
#include "softdrone/grasp/rigid_hinged_gripper.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

using test::kFingerLength;
using test::kFingerWidth;

constexpr double kDensity = 1000.0;

RigidGripperOptions servo_to(std::function<Eigen::VectorXd(double)> angles,
                             double max_torque = 0.2) {
  RigidGripperOptions o;
  o.angles = std::move(angles);
  o.max_torque = max_torque;
  return o;
}

AffineBody far_sphere() {
  return test::sphere(0.02, 300.0);
}
Eigen::Isometry3d far_away() {
  return Eigen::Isometry3d(Eigen::Translation3d(1.0, 0.0, 0.0205));
}

TEST(RigidGripper, OpposingFingersShareAHingeWithTheBoxInertia) {
  const RigidHingedGripper g(test::two_finger_scene(), Eigen::Isometry3d::Identity(),
                             servo_to([](double) { return Eigen::VectorXd::Zero(1); }),
                             far_sphere(), far_away(), {});
  ASSERT_EQ(g.num_hinges(), 1);
  EXPECT_EQ(g.finger_hinges(), (std::vector<int>{0, 0}));
  // Each box about the axis through its top face's centre, across it: m (L^2 / 3 + w^2 / 12).
  const double m = kDensity * kFingerWidth * kFingerWidth * kFingerLength;
  const double box = m * (kFingerLength * kFingerLength / 3.0 + kFingerWidth * kFingerWidth / 12.0);
  EXPECT_NEAR(g.hinge_inertias()[0] / (2.0 * box), 1.0, 1e-9);
  EXPECT_NEAR(g.fingers_mass() / (2.0 * m), 1.0, 1e-12);
  // The default bandwidth: K = I (2 pi 10 Hz)^2.
  EXPECT_NEAR(g.servos()[0].stiffness / (2.0 * box * std::pow(2.0 * M_PI * 10.0, 2)), 1.0, 1e-12);
}

TEST(RigidGripper, ServoHoldsTheCommandAgainstGravityAndTheDroneCarriesTheWeight) {
  const double angle = 0.3;
  RigidHingedGripper g(test::two_finger_scene(), Eigen::Isometry3d::Identity(),
                       servo_to([=](double) { return Eigen::VectorXd::Constant(1, angle); }, 1.0),
                       far_sphere(), far_away(), {});
  const RigidBodyState base = test::hovering_at(0.5);
  g.initialise(0.0, base, Eigen::VectorXd());
  for (int k = 1; k <= 100; ++k) {
    const GripperAdvance a = g.advance_to(0.01 * k, base, {});
    ASSERT_TRUE(a.converged) << a.failure;
  }
  // Settled: the servo's torque is the weight's about the hinges, 2 m g (L / 2) sin(theta).
  const double m = kDensity * kFingerWidth * kFingerWidth * kFingerLength;
  const double theta = g.hinge_angles()[0];
  EXPECT_NEAR(theta, angle, 0.03);
  EXPECT_LT(theta, angle);  // it sags toward hanging
  EXPECT_NEAR(g.hinge_torques()[0] / (2.0 * m * 9.81 * 0.5 * kFingerLength * std::sin(theta)), 1.0,
              0.01);
  Eigen::Vector3d force, torque;
  g.pin_wrench(force, torque);
  EXPECT_NEAR(force.z() / (-2.0 * m * 9.81), 1.0, 1e-4);
  EXPECT_LT(force.head<2>().norm(), 1e-6);
  EXPECT_LT(torque.norm(), 1e-6);  // the pair is symmetric about the drone's centre
}

TEST(RigidGripper, ServoStallsAtItsTorqueOnASphereBetweenTheFingers) {
  const double radius = 0.025, stall = 0.1;
  const AffineBody ball = test::sphere(radius, 300.0);
  const Eigen::Isometry3d at(Eigen::Translation3d(0.0, 0.0, radius + 0.5e-3));
  DynamicGripperOptions options;
  options.finger_object.friction = 0.8;
  RigidHingedGripper g(
      test::two_finger_scene(), Eigen::Isometry3d::Identity(),
      servo_to([](double t) { return Eigen::VectorXd::Constant(1, 0.4 * std::min(1.0, t / 0.3)); },
               stall),
      ball, at, options);
  const RigidBodyState base = test::hovering_at(kFingerLength + 0.008);
  g.initialise(0.0, base, Eigen::VectorXd());
  double closest = 1.0;
  for (int k = 1; k <= 80; ++k) {
    const GripperAdvance a = g.advance_to(0.01 * k, base, {});
    ASSERT_TRUE(a.converged) << a.failure;
    closest = std::min(closest, g.contact_report().min_object_gap);
  }
  // The inner faces 1 cm from the sphere touch it near 5 degrees; the servo stalls there.
  EXPECT_LT(g.hinge_angles()[0], 0.15);
  EXPECT_GT(g.hinge_angles()[0], 0.05);
  EXPECT_GT(g.hinge_torques()[0], 0.85 * stall);
  EXPECT_LE(g.hinge_torques()[0], stall);
  EXPECT_GT(g.contact_report().object_contacts, 0);
  EXPECT_GT(closest, 0.0);
  // The sphere stays between the fingers, on the ground.
  EXPECT_LT(g.object_pose().translation().head<2>().norm(), 2e-3);
}

TEST(RigidGripper, CarriesTheHeldSphereThroughFrameJumpsWithoutSplittingTheSteps) {
  // Closed on the sphere on the ground, the gripper moves sideways at 0.5 m/s: each 5 ms step
  // moves the trailing finger 2.5 mm into the gap of a fraction of a millimetre to the sphere.
  // The steps start with the sphere carried along (none split), and it goes with the gripper,
  // never entered.
  const double radius = 0.025, z0 = kFingerLength + 0.008, speed = 0.5;
  DynamicGripperOptions options;
  options.finger_object.friction = 0.8;
  RigidHingedGripper g(
      test::two_finger_scene(), Eigen::Isometry3d::Identity(),
      servo_to([](double t) { return Eigen::VectorXd::Constant(1, 0.3 * std::min(1.0, t / 0.3)); },
               0.2),
      test::sphere(radius, 300.0),
      Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, radius + 0.5e-3)), options);
  RigidBodyState base = test::hovering_at(z0);
  g.initialise(0.0, base, Eigen::VectorXd());
  for (int k = 1; k <= 50; ++k) ASSERT_TRUE(g.advance_to(0.01 * k, base, {}).converged);
  ASSERT_GT(g.contact_report().object_contacts, 0);
  base.velocity.x() = speed;
  int carried = 0;
  for (int k = 1; k <= 20; ++k) {
    base.position.x() = speed * 0.01 * k;
    const GripperAdvance a = g.advance_to(0.5 + 0.01 * k, base, {});
    ASSERT_TRUE(a.converged) << a.failure;
    EXPECT_EQ(a.steps, 2) << "t = " << 0.5 + 0.01 * k;  // two whole 5 ms steps a tick
    EXPECT_EQ(a.substeps, 2);
    carried += a.carried_steps;
    EXPECT_GT(g.contact_report().min_object_gap, 0.0);
  }
  EXPECT_GT(carried, 20);
  const Eigen::Vector3d ball = g.object_pose().translation();
  EXPECT_NEAR(ball.x(), base.position.x(), 0.01) << "the sphere at " << ball.transpose();
  EXPECT_GT(ball.z(), radius);  // on the ground, not in it
}

TEST(RigidGripper, RefusesAnAngleScheduleOfTheWrongWidth) {
  RigidHingedGripper g(test::two_finger_scene(), Eigen::Isometry3d::Identity(),
                       servo_to([](double) { return Eigen::VectorXd::Zero(2); }), far_sphere(),
                       far_away(), {});
  EXPECT_THROW(g.initialise(0.0, test::hovering_at(0.5), Eigen::VectorXd()), InputError);
}

TEST(RigidGripper, ATrialWithItGraspsAndLiftsTheSphere) {
  GraspTrialSpec spec;
  spec.gripper = test::two_finger_scene();
  const double radius = 0.025, z0 = kFingerLength + 0.008;
  spec.object = test::sphere(radius, 300.0);
  spec.object_pose = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, radius + 0.5e-3));
  spec.rigid = std::make_shared<RigidGripperOptions>(servo_to(
      [](double t) { return Eigen::VectorXd::Constant(1, 0.3 * std::min(1.0, t / 0.3)); }, 0.2));
  spec.dynamics.finger_object.friction = 0.8;
  spec.flight.body.mass = 1.0;
  spec.flight.duration = 1.2;
  spec.flight.initial = test::hovering_at(z0);
  spec.flight.reference = [=](double t) {
    FlatReference r;
    const double s = std::clamp((t - 0.4) / 0.6, 0.0, 1.0);
    r.position = Eigen::Vector3d(0.0, 0.0, z0 + 0.1 * s * s * (3.0 - 2.0 * s));
    if (t > 0.4 && t < 1.0) r.velocity.z() = 0.1 / 0.6 * 6.0 * s * (1.0 - s);
    return r;
  };
  const GraspTrialResult r = run_grasp_trial(spec);
  ASSERT_TRUE(r.gripper_converged) << r.gripper_failure;
  EXPECT_TRUE(r.rigid);
  EXPECT_EQ(r.verdict.outcome, GraspOutcome::success) << r.verdict.reason;
  EXPECT_GT(r.object_lift_m, 0.08);
  EXPECT_EQ(r.max_penetration_m, 0.0);
}

}  // namespace
}  // namespace softdrone
