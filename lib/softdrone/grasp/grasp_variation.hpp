#pragma once
// One trial of a grasp study (thesis Sec. 4.1: Figs. 4-3 to 4-5) from a base trial: the drone's
// start moved relative to the object (the trajectory's first waypoint; the flight starts on the
// new reference if the base's does), the grasp velocity scaled to a speed (the trajectory's
// grasp waypoint), and the gripper's Young's modulus. The trajectory is re-solved (min snap,
// the same waypoint times and constraints otherwise).
#include <Eigen/Core>
#include <optional>

#include "softdrone/grasp/grasp_trial.hpp"

namespace softdrone {

struct GraspVariation {
  // The drone's start relative to the object's centre (m, world): the first waypoint's position
  // (a NaN component keeps the trial's own start on that axis).
  std::optional<Eigen::Vector3d> start_offset;
  Eigen::Vector3d start_jitter = Eigen::Vector3d::Zero();  // added to the start (m)
  // The horizontal speed at the grasp waypoint (m/s): its velocity scaled to it (direction and
  // the vertical-to-horizontal ratio kept).
  std::optional<double> grasp_speed;
  std::optional<double> youngs_modulus;  // Pa, the soft fingers'
  std::optional<double> winch_speed;     // m/s, the soft fingers' winches (GraspTrialSpec)
};

// The grasp waypoint of a trajectory: the interior waypoint whose velocity is fixed and has the
// largest horizontal speed; -1 if none (a trajectory that stops everywhere it is constrained).
int grasp_waypoint(const MinSnapProblem& problem);

// BASE with VARIATION applied. InputError (naming the base's trajectory file) if the variation
// moves waypoints of a trial whose reference is not a trajectory, asks for a grasp speed of a
// trajectory without a grasp waypoint (or one with zero horizontal velocity there), or the
// re-solved trajectory fails.
GraspTrialSpec vary_grasp_trial(const GraspTrialSpec& base, const GraspVariation& variation);

}  // namespace softdrone
