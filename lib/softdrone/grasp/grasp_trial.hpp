#pragma once
// One dynamic grasp trial (thesis Sec. 2.3.3, 4.1): the drone flies its reference (a min-snap
// trajectory to the grasp) under its controller with rotor limits; the dynamic gripper
// (dynamic_gripper.hpp) hangs from it, its tendons following the open-loop schedule, and grasps
// (or not) the object on the ground; the pins' reaction acts on the drone at every control tick.
// The result says what happened and why (grasp_outcome.hpp), with the history to look at.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "softdrone/control/simulator.hpp"
#include "softdrone/grasp/dynamic_gripper.hpp"
#include "softdrone/grasp/grasp_outcome.hpp"
#include "softdrone/grasp/rigid_hinged_gripper.hpp"
#include "softdrone/rom/reduced_model.hpp"
#include "softdrone/trajectory/trajectory_spec.hpp"

namespace softdrone {

struct GraspTrialSpec {
  SimulationConfig flight;  // drone, controller, reference, duration (its load is the gripper)
  // The flight's min-snap reference as read, when it is one (grasp_variation.hpp moves its
  // start and grasp waypoints), its file, and whether the flight starts on the reference.
  std::optional<TrajectorySpec> trajectory;
  std::filesystem::path trajectory_file;
  bool nominal_start = false;
  FemScene gripper;
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();  // gripper frame in the body frame
  std::function<Eigen::VectorXd(double)> schedule;          // rest lengths; empty: the scene's
  // > 0: the winches wind the schedule's setpoints at most this fast (m/s, winch_schedule.hpp);
  // 0: the rest lengths are the setpoints. The rigid comparator's servos have their own limits.
  double winch_speed = 0.0;
  AffineBody object;
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();  // world, resting or above
  DynamicGripperOptions dynamics;
  // The fingers' reduced model (ReducedDynamicGripper); none: the full FEM (DynamicGripper).
  std::shared_ptr<const ReducedModel> rom;
  // The rigid hinged comparator (RigidHingedGripper) instead of the soft fingers; none: soft.
  std::shared_ptr<const RigidGripperOptions> rigid;
  GraspCriteria criteria;
  double history_rate_hz = 50.0;  // frames of the history (finger nodes, object, drone)
  std::function<bool()> cancel;   // polled every control tick
  std::function<void(double t, const WorldContactReport&)> progress;  // every control tick
};

struct GraspHistory {
  std::vector<double> time;
  std::vector<Eigen::Vector3d> drone_position, object_position;
  std::vector<Eigen::Matrix3d> drone_rotation, object_rotation;
  std::vector<Eigen::MatrixXd> finger_nodes;  // world, #nodes by 3 per frame
  std::vector<double> max_contact_force, min_object_gap;
};

struct GraspTrialResult {
  GraspVerdict verdict;
  GraspObservations observations;
  double object_lift_m = 0.0;      // the object's rise at the end
  double max_penetration_m = 0.0;  // the deepest a node went into the object or the ground
  double min_gap_m = 0.0;          // the closest any contact came (> 0: never touched through)
  double max_contact_force_N = 0.0;
  int steps = 0, newton_iterations = 0;
  double wall_seconds = 0.0;
  bool gripper_converged = true;  // false: a step failed; the flight stopped there
  // The fingers jammed (GripperAdvance::jammed): a physical end, classified (the drone's motion
  // was blocked: unstable), not a solver failure; gripper_converged stays true.
  bool jammed = false;
  double jam_time = 0.0;
  std::string gripper_failure;
  bool cancelled = false;
  bool reduced = false;  // the fingers ran on their reduced model
  bool rigid = false;    // the rigid hinged comparator ran
  SimulationResult flight;
  GraspHistory history;
};

// Throws InputError for an invalid spec (options, an object below the ground, ...).
GraspTrialResult run_grasp_trial(const GraspTrialSpec& spec);

}  // namespace softdrone
