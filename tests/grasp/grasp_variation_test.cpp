// A grasp study's trial variations: the start moved relative to the object (NaN axes kept), a
// random repeat offset added, the grasp waypoint's velocity scaled to a horizontal speed, the
// flight starting on the new reference, and clear errors where a variation has nothing to act on.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "grasp_test_util.hpp"
#include "softdrone/grasp/grasp_variation.hpp"
#include "softdrone/io/input_error.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {

GraspTrialSpec trial_with_trajectory() {
  GraspTrialSpec spec;
  spec.gripper = test::two_finger_scene();
  spec.object = test::sphere(0.02, 300.0);
  spec.object_pose = Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.0, 0.0205));
  const test::TempDir dir("softdrone_grasp_variation");
  std::ofstream(dir / "path.json") << R"({"waypoints": [
    {"t": 0.0, "p": [-0.5, 0, 0.6]},
    {"t": 1.0, "p": [0.5, 0, 0.2], "v": [0.4, 0, -0.1]},
    {"t": 2.0, "p": [1.0, 0, 0.5]}]})";
  spec.trajectory = load_trajectory_spec(dir / "path.json");
  spec.nominal_start = true;
  spec.flight.body.mass = 1.0;
  return spec;
}

TEST(GraspVariation, MovesTheStartRelativeToTheObjectAndKeepsTheOtherAxes) {
  const GraspTrialSpec base = trial_with_trajectory();
  GraspVariation v;
  v.start_offset = Eigen::Vector3d(-0.3, std::numeric_limits<double>::quiet_NaN(), 0.4);
  v.start_jitter = Eigen::Vector3d(0.01, -0.02, 0.0);
  const GraspTrialSpec s = vary_grasp_trial(base, v);
  const Eigen::Vector3d start = s.flight.reference(0.0).position;
  EXPECT_NEAR(start.x(), 0.5 - 0.3 + 0.01, 1e-9);
  EXPECT_NEAR(start.y(), 0.0 - 0.02, 1e-9);  // the trial's own y, plus the jitter
  EXPECT_NEAR(start.z(), 0.0205 + 0.4, 1e-9);
  // The grasp waypoint is where it was; the flight starts on the new reference.
  EXPECT_NEAR((s.flight.reference(1.0).position - Eigen::Vector3d(0.5, 0.0, 0.2)).norm(), 0.0,
              1e-9);
  EXPECT_NEAR((s.flight.initial.position - start).norm(), 0.0, 1e-12);
}

TEST(GraspVariation, ScalesTheGraspVelocityToTheHorizontalSpeed) {
  const GraspTrialSpec base = trial_with_trajectory();
  EXPECT_EQ(grasp_waypoint(base.trajectory->problem), 1);
  GraspVariation v;
  v.grasp_speed = 1.5;
  const GraspTrialSpec s = vary_grasp_trial(base, v);
  const Eigen::Vector3d vel = s.flight.reference(1.0).velocity;
  EXPECT_NEAR(vel.head<2>().norm(), 1.5, 1e-9);
  EXPECT_NEAR(vel.z(), -0.1 * 1.5 / 0.4, 1e-9);  // the descent scaled with it
}

TEST(GraspVariation, ChangesTheGrippersModulusAndRefusesWhatItCannotVary) {
  GraspVariation stiff;
  stiff.youngs_modulus = 2e5;
  GraspTrialSpec no_trajectory = trial_with_trajectory();
  no_trajectory.trajectory.reset();
  EXPECT_EQ(vary_grasp_trial(no_trajectory, stiff).gripper.material.youngs_modulus, 2e5);
  GraspVariation moved;
  moved.start_offset = Eigen::Vector3d(0.1, 0.0, 0.3);
  EXPECT_THROW(vary_grasp_trial(no_trajectory, moved), InputError);
  // A winch speed limits a tendon schedule; without one there is nothing to limit.
  GraspVariation winch;
  winch.winch_speed = 0.3;
  EXPECT_THROW(vary_grasp_trial(no_trajectory, winch), InputError);
  GraspTrialSpec scheduled = no_trajectory;
  scheduled.schedule = [](double) { return Eigen::VectorXd::Constant(2, 0.1); };
  EXPECT_EQ(vary_grasp_trial(scheduled, winch).winch_speed, 0.3);
  winch.winch_speed = -1.0;
  EXPECT_THROW(vary_grasp_trial(scheduled, winch), InputError);
  GraspTrialSpec stops = trial_with_trajectory();
  stops.trajectory->problem.waypoints[1].fixed.resize(1);  // no velocity at the middle waypoint
  GraspVariation fast;
  fast.grasp_speed = 1.0;
  EXPECT_THROW(vary_grasp_trial(stops, fast), InputError);
}

}  // namespace
}  // namespace softdrone
