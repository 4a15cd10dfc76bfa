// The outcome of a trial from what it saw: every branch of the thesis' count, with its reason.
#include <gtest/gtest.h>

#include "softdrone/grasp/grasp_outcome.hpp"

namespace softdrone {
namespace {

GraspObservations lifted_and_held() {
  GraspObservations s;
  s.start = Eigen::Vector3d(0.0, 0.0, 0.04);
  s.end = Eigen::Vector3d(0.3, 0.0, 0.30);
  s.max_lift = 0.3;
  s.touched = true;
  s.end_contacts = 12;
  s.end_axis_distance = 0.01;
  return s;
}

TEST(GraspOutcome, LiftedAndHeldWithAStableDroneIsASuccess) {
  const GraspVerdict v = classify_grasp(lifted_and_held());
  EXPECT_EQ(v.outcome, GraspOutcome::success);
  EXPECT_NE(v.reason.find("lifted 0.260 m"), std::string::npos) << v.reason;
}

TEST(GraspOutcome, ADivergedControllerAfterTouchingIsAPostGraspFailure) {
  GraspObservations s = lifted_and_held();
  s.drone_stable = false;
  EXPECT_EQ(classify_grasp(s).outcome, GraspOutcome::post_grasp_failure);
  s.touched = false;
  EXPECT_EQ(classify_grasp(s).outcome, GraspOutcome::miss);
}

TEST(GraspOutcome, LiftedThenDroppedIsAPostGraspFailure) {
  GraspObservations s = lifted_and_held();
  s.end = s.start;
  s.end_contacts = 0;
  const GraspVerdict v = classify_grasp(s);
  EXPECT_EQ(v.outcome, GraspOutcome::post_grasp_failure);
  EXPECT_NE(v.reason.find("dropped"), std::string::npos) << v.reason;
}

TEST(GraspOutcome, UntouchedIsAMissAndPushedSidewaysIsKnockedAway) {
  GraspObservations s;
  s.start = Eigen::Vector3d(0.0, 0.0, 0.04);
  s.end = s.start;
  EXPECT_EQ(classify_grasp(s).outcome, GraspOutcome::miss);
  s.touched = true;
  s.end = Eigen::Vector3d(0.2, 0.05, 0.04);
  EXPECT_EQ(classify_grasp(s).outcome, GraspOutcome::knocked_away);
  s.end = Eigen::Vector3d(0.01, 0.0, 0.045);  // touched, barely moved
  EXPECT_EQ(classify_grasp(s).outcome, GraspOutcome::miss);
}

TEST(GraspOutcome, LiftedButNotBetweenTheFingersIsNoSuccess) {
  GraspObservations s = lifted_and_held();
  s.end_axis_distance = 0.5;  // riding on the outside of a finger, say
  EXPECT_NE(classify_grasp(s).outcome, GraspOutcome::success);
  GraspCriteria strict;
  strict.lift_m = 0.5;
  EXPECT_NE(classify_grasp(lifted_and_held(), strict).outcome, GraspOutcome::success);
  GraspCriteria bad;
  bad.knocked_m = 0.0;
  EXPECT_FALSE(bad.is_valid());
}

}  // namespace
}  // namespace softdrone
