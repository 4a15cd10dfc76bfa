#include "softdrone/grasp/grasp_trial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "softdrone/control/winch_schedule.hpp"
#include "softdrone/grasp/reduced_dynamic_gripper.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

// What the trial tracks while it runs (shared with the load's wrench callable).
struct TrialState {
  GraspTrialResult* result = nullptr;
  double next_frame = 0.0;
  bool failed = false;
  LoadWrench last;
};

void record_frame(GraspHistory& h, double t, const RigidBodyState& drone, const GripperInTime& g,
                  const WorldContactReport& c) {
  h.time.push_back(t);
  h.drone_position.push_back(drone.position);
  h.drone_rotation.push_back(drone.rotation);
  const Eigen::Isometry3d object = g.object_pose();
  h.object_position.push_back(object.translation());
  h.object_rotation.push_back(object.linear());
  h.finger_nodes.push_back(g.finger_positions());
  h.max_contact_force.push_back(c.max_contact_force);
  h.min_object_gap.push_back(c.min_object_gap);
}

}  // namespace

GraspTrialResult run_grasp_trial(const GraspTrialSpec& spec) {
  std::string error;
  if (!spec.criteria.is_valid(&error)) throw InputError("grasp criteria: " + error);
  if (!(spec.history_rate_hz > 0.0)) throw InputError("grasp: history_rate_hz must be > 0");
  const auto wall_start = std::chrono::steady_clock::now();
  GraspTrialResult result;
  std::unique_ptr<GripperInTime> chosen;
  if (spec.rigid)
    chosen = std::make_unique<RigidHingedGripper>(spec.gripper, spec.mount, *spec.rigid,
                                                  spec.object, spec.object_pose, spec.dynamics);
  else if (spec.rom)
    chosen = std::make_unique<ReducedDynamicGripper>(spec.gripper, spec.mount, *spec.rom,
                                                     spec.object, spec.object_pose, spec.dynamics);
  else
    chosen = std::make_unique<DynamicGripper>(spec.gripper, spec.mount, spec.object,
                                              spec.object_pose, spec.dynamics);
  GripperInTime& gripper = *chosen;
  result.reduced = spec.rom != nullptr && !spec.rigid;
  result.rigid = spec.rigid != nullptr;
  const std::function<Eigen::VectorXd(double)> schedule =
      spec.schedule && spec.winch_speed > 0.0
          ? winch_limited_schedule(spec.schedule, spec.winch_speed, spec.flight.duration)
          : spec.schedule;
  const auto lengths = [&](double t) { return schedule ? schedule(t) : spec.gripper.rest_lengths; };
  const SolveSummary start = gripper.initialise(0.0, spec.flight.initial, lengths(0.0));
  if (!start.converged())
    throw ComputationError("grasp: the fingers' starting equilibrium failed: " + start.report());
  const Eigen::Vector3d object_start = gripper.object_pose().translation();
  result.min_gap_m = std::numeric_limits<double>::infinity();

  auto state = std::make_shared<TrialState>();
  state->result = &result;
  SimulationConfig flight = spec.flight;
  flight.load = LoadModel{};
  flight.load.name = "dynamic_fem";
  flight.load.carried_mass = gripper.fingers_mass();
  flight.load.wrench = [&, state](const LoadInput& in) {
    if (state->failed) return state->last;
    const auto t0 = std::chrono::steady_clock::now();
    const GripperAdvance a = gripper.advance_to(in.t, in.state, schedule);
    result.steps += a.steps;
    result.newton_iterations += a.newton_iterations;
    if (!a.converged) {
      state->failed = true;
      result.jammed = a.jammed;
      result.jam_time = a.jam_time;
      result.gripper_converged = a.jammed;
      result.gripper_failure = a.failure;
    }
    const WorldContactReport c = gripper.contact_report();
    result.min_gap_m = std::min({result.min_gap_m, c.min_object_gap, c.min_ground_gap});
    result.max_contact_force_N = std::max(result.max_contact_force_N, c.max_contact_force);
    if (c.object_contacts > 0) result.observations.touched = true;
    result.observations.max_lift = std::max(
        result.observations.max_lift, gripper.object_pose().translation().z() - object_start.z());
    if (in.t >= state->next_frame - 1e-9) {
      record_frame(result.history, in.t, in.state, gripper, c);
      state->next_frame += 1.0 / spec.history_rate_hz;
    }
    if (spec.progress) spec.progress(in.t, c);
    LoadWrench w;
    gripper.pin_wrench(w.force, w.torque);
    w.solve.solved = true;
    w.solve.converged = a.converged;
    w.solve.iterations = a.newton_iterations;
    w.solve.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state->last = w;
    return w;
  };
  flight.cancel = [&, state] {
    if (spec.cancel && spec.cancel()) result.cancelled = true;
    return result.cancelled || state->failed;
  };
  result.flight = simulate(flight);
  // The simulator's last tick records the state without asking for a wrench: carry the
  // gripper over that last interval too.
  RigidBodyState drone;
  const Eigen::Index last = static_cast<Eigen::Index>(result.flight.time.size()) - 1;
  drone.position = result.flight.position.row(last).transpose();
  drone.velocity = result.flight.velocity.row(last).transpose();
  for (int k = 0; k < 9; ++k) drone.rotation(k / 3, k % 3) = result.flight.rotation(last, k);
  drone.angular_velocity = result.flight.angular_velocity.row(last).transpose();
  const double t_end = result.flight.time.back();
  if (!state->failed && gripper.time() < t_end - 1e-9) {
    LoadInput in;
    in.t = t_end;
    in.state = drone;
    flight.load.wrench(in);
  }

  // What it saw at the end.
  GraspObservations& seen = result.observations;
  const WorldContactReport end = gripper.contact_report();
  seen.start = object_start;
  seen.end = gripper.object_pose().translation();
  seen.end_contacts = end.object_contacts;
  const Eigen::Vector3d in_gripper = (drone_pose(drone) * spec.mount).inverse() * seen.end;
  seen.end_axis_distance = in_gripper.head<2>().norm();
  seen.drone_stable = result.flight.status == SimulationStatus::ok && !state->failed &&
                      result.flight.final_position_error < spec.criteria.stable_error_m;
  result.verdict = classify_grasp(seen, spec.criteria);
  if (!result.gripper_converged)
    result.verdict.reason = "the gripper's time step failed: " + result.gripper_failure;
  if (result.jammed) {
    char when[32];
    std::snprintf(when, sizeof when, "%.3f", result.jam_time);
    result.verdict.reason = std::string(to_string(result.verdict.outcome)) + ": at t = " + when +
                            " s the drone pressed a finger into the " +
                            (seen.touched ? "object or the ground" : "ground") +
                            ", an impact the carried fingers cannot absorb (" +
                            result.gripper_failure + ")";
  }
  if (result.cancelled) result.verdict.reason = "cancelled";
  result.object_lift_m = seen.end.z() - seen.start.z();
  result.max_penetration_m = std::max(0.0, -result.min_gap_m);
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace softdrone
