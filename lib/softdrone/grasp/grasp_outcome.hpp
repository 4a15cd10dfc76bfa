#pragma once
// The outcome of a dynamic grasp trial, counted as the thesis counts them (Sec. 4.1): success
// (the object lifted at least 5 cm and held between the fingers at the end, the drone stable),
// miss, knocked away, post-grasp failure (lifted or grasped, then lost: the controller diverged
// or the object dropped), each with the reason in words.
#include <Eigen/Core>
#include <string>

namespace softdrone {

enum class GraspOutcome { success, miss, knocked_away, post_grasp_failure };
const char* to_string(GraspOutcome outcome);

struct GraspCriteria {
  double lift_m = 0.05;         // the object's rise over its start that counts as lifted
  double held_radius_m = 0.15;  // held: its centre this close to the gripper's axis at the end
  double knocked_m = 0.03;      // touched and moved this far sideways without a lift
  double stable_error_m = 0.5;  // the drone is stable if its final position error is below
  bool is_valid(std::string* error = nullptr) const;
};

// What a trial saw.
struct GraspObservations {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // object centre at the start (world)
  Eigen::Vector3d end = Eigen::Vector3d::Zero();    // and at the end
  double max_lift = 0.0;           // highest rise over the start during the trial (m)
  bool touched = false;            // a finger was within the barrier distance of the object
  int end_contacts = 0;            // finger nodes touching it at the end
  double end_axis_distance = 0.0;  // its centre's distance from the gripper's vertical axis (m)
  bool drone_stable = true;        // the flight ended without diverging
};

struct GraspVerdict {
  GraspOutcome outcome = GraspOutcome::miss;
  std::string reason;
};

GraspVerdict classify_grasp(const GraspObservations& seen, const GraspCriteria& criteria = {});

}  // namespace softdrone
