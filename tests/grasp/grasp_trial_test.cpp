// The grasp trial closed loop: a drone hovering with the two-finger gripper closes on a sphere
// and climbs; the outcome is a success with the object carried up, and the pins' reaction
// reached the drone (its thrust rose by the object's weight after the lift).
#include <gtest/gtest.h>

#include <cmath>

#include "grasp_test_util.hpp"
#include "softdrone/grasp/grasp_trial.hpp"

namespace softdrone {
namespace {

// Hover at Z0 until T0, then climb by RISE over DURATION along a quintic (rest to rest).
std::function<FlatReference(double)> hover_then_climb(double z0, double t0, double rise,
                                                      double duration) {
  return [=](double t) {
    FlatReference r;
    const double s = std::clamp((t - t0) / duration, 0.0, 1.0);
    const bool moving = t > t0 && t < t0 + duration;
    const double d = duration;
    r.position = Eigen::Vector3d(
        0.0, 0.0, z0 + rise * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5)));
    if (moving) {
      r.velocity.z() = rise / d * (30 * s * s - 60 * std::pow(s, 3) + 30 * std::pow(s, 4));
      r.acceleration.z() = rise / (d * d) * (60 * s - 180 * s * s + 120 * std::pow(s, 3));
      r.jerk.z() = rise / (d * d * d) * (60 - 360 * s + 360 * s * s);
      r.snap.z() = rise / (d * d * d * d) * (-360 + 720 * s);
    }
    return r;
  };
}

TEST(GraspTrial, AHoveringDroneClosesOnASphereAndCarriesItUp) {
  GraspTrialSpec spec;
  spec.gripper = test::two_finger_scene();
  const double radius = 0.025, z0 = test::kFingerLength + 0.008;
  spec.object = test::sphere(radius, 300.0);
  spec.object_pose = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, radius + 0.5e-3));
  spec.schedule = [](double t) {
    return Eigen::VectorXd::Constant(1, test::kFingerLength - 0.03 * std::min(1.0, t / 0.3));
  };
  spec.dynamics.integration.rayleigh_mass = 5.0;
  spec.dynamics.finger_object.friction = 0.8;
  spec.flight.body.mass = 1.0;
  spec.flight.duration = 1.2;
  spec.flight.reference = hover_then_climb(z0, 0.4, 0.1, 0.6);
  spec.flight.initial = test::hovering_at(z0);
  spec.history_rate_hz = 20.0;
  const GraspTrialResult r = run_grasp_trial(spec);
  ASSERT_TRUE(r.gripper_converged) << r.gripper_failure;
  EXPECT_EQ(r.verdict.outcome, GraspOutcome::success) << r.verdict.reason;
  EXPECT_GT(r.object_lift_m, 0.08);
  EXPECT_GT(r.min_gap_m, 0.0);
  EXPECT_EQ(r.max_penetration_m, 0.0);
  EXPECT_GT(r.max_contact_force_N, 0.0);
  EXPECT_EQ(r.history.time.size(), 25u);  // 0, 0.05, ..., 1.2
  // After the climb the drone holds the fingers and the object: its thrust carries them.
  const double carried =
      spec.object.mass + 2 * 1000.0 * std::pow(test::kFingerWidth, 2) * test::kFingerLength;
  const double thrust = r.flight.thrust.back();
  EXPECT_NEAR(thrust / ((spec.flight.body.mass + carried) * 9.81), 1.0, 0.02) << thrust;
}

}  // namespace
}  // namespace softdrone
