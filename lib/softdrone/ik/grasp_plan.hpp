#pragma once
// The open-loop grasp plan (thesis Sec. 2.2.4, 2.3.3): given the drone's nominal trajectory,
// the target centroid o and the grasp time t_g, find the end of the approach t_a by root
// finding (the leading fingers' base passes over the target), solve the tendon IK for the
// approach objective at the pose at t_a and for C_grasp at the pose at t_g, and interpolate the
// rest lengths linearly 0 -> t_a -> t_g, held afterwards. Both IKs start from the initial
// rest lengths.
#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/ik/drone_trajectory.hpp"
#include "softdrone/ik/fingertip_model.hpp"
#include "softdrone/ik/tendon_ik.hpp"
#include "softdrone/ik/tendon_schedule.hpp"

namespace softdrone::ik {

// A plan file (docs/ik.md): all lengths in m, times in s.
struct GraspPlanSpec {
  std::filesystem::path file;
  std::filesystem::path design_path;
  FingerDesign design;
  std::optional<std::filesystem::path> scene_path;  // FEM scene; none: the kinematic model
  // A reduced model of the scene's finger (docs/rom.md): the IKs' equilibria on it, the full
  // model's certificate of the answer. None: the full FEM.
  std::optional<std::filesystem::path> rom_path;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double grasp_time = 0.0;
  double final_time = 0.0;
  std::shared_ptr<const DroneTrajectory> trajectory;
  IkObjective approach_objective = IkObjective::approach_c2;
  optim::Method method = optim::Method::ipopt;
  IkStrategy strategy = IkStrategy::trust_region;
  Eigen::Vector4d initial_rest_lengths = Eigen::Vector4d::Zero();
  // Horizontal distance from the drone's centre to the base of the leading fingers along the
  // direction of travel (default: half the palm width, the mounting edge).
  double leading_offset = 0.0;
  bool inertial_load = true;  // apply the trajectory's acceleration as a body load
  double stream_rate_hz = 50.0;
  double schedule_rate_hz = 100.0;
  int vtu_frames = 25;
  int max_iterations = 200;
  // The winches' speed (m/s; 0: unbounded, the thesis' schedule). With a bound the schedule
  // starts closing early enough that winches of this speed reach l*(t_g) at t_g
  // (approach_setpoint_time).
  double winch_speed = 0.0;
};

// Reads and validates PATH (strict: unknown keys, wrong types and ranges are InputErrors naming
// the file and field). Rejects designs whose winch travel exceeds the 0-255 mm of the byte
// stream, and targets out of the gripper's reach at t_g.
GraspPlanSpec load_grasp_plan(const std::filesystem::path& path);

struct ApproachTime {
  double t_a = 0.0;
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // horizontal unit direction of travel
  int leading_pair = 0;  // 0: fingers 0, 1 (+x palm edge) lead; 1: fingers 2, 3
  int iterations = 0;    // root-finder iterations
};

// Sec. 2.3.3: the time in (0, t_g) at which the signed horizontal distance
//   h(t) = d . (o - p(t)) - leading_offset
// along the direction of travel d (the horizontal velocity at t_g) crosses zero, i.e. the base
// of the leading fingers passes over the target. Brackets the first sign change on a grid, then
// TOMS 748 (a Brent-type bracketing method). Throws InputError (naming FILE and the field
// "trajectory") if t_a falls outside [0, t_g].
ApproachTime find_approach_time(const DroneTrajectory& trajectory, const Eigen::Vector3d& target,
                                double leading_offset, double t_g,
                                const std::filesystem::path& file = {});

// The drone's state at T as the gripper sees it: level attitude at the trajectory position;
// the trajectory's acceleration as the base acceleration when INERTIAL_LOAD.
BaseState base_state_at(const DroneTrajectory& trajectory, double t, bool inertial_load);

// converged; solvable_edge when an IK stopped at the edge of what the forward model can solve
// (IkResult::usable(), the plan is still valid); or ik_failed (see the two results).
enum class GraspPlanStatus { converged, solvable_edge, ik_failed };
const char* to_string(GraspPlanStatus status);

struct GraspPlan {
  GraspPlanStatus status = GraspPlanStatus::ik_failed;
  ApproachTime approach_time;
  BaseState approach_base, grasp_base;
  IkResult approach;  // l*(t_a)
  IkResult grasp;     // l*(t_g)
  std::optional<TendonSchedule> schedule;
  // When the schedule reaches l*(t_a): t_a, or earlier with a winch speed whose closing ramp
  // |l*(t_g) - l*(t_a)|_inf / v does not fit into [t_a, t_g].
  double approach_setpoint_time = 0.0;
  double j_tendon = 0.0;  // (2.5), m/s
  double time_s = 0.0;
};

// When a schedule through APPROACH (reached at T_A by the thesis' timing) and GRASP (at T_G) from
// INITIAL must reach APPROACH for winches of speed V (m/s, > 0): min(T_A, T_G - closing), closing
// = |GRASP - APPROACH|_inf / V. InputError naming FILE's "winch_speed_m_s" if the opening
// |APPROACH - INITIAL|_inf / V does not fit before it.
double winch_approach_time(const Eigen::Vector4d& initial, const Eigen::Vector4d& approach,
                           const Eigen::Vector4d& grasp, double t_a, double t_g, double v,
                           const std::filesystem::path& file = {});

// Plans the grasp of SPEC on MODEL (its rest lengths must be the four coupled lengths).
GraspPlan plan_grasp(const GraspPlanSpec& spec, FingertipModel& model);

}  // namespace softdrone::ik
