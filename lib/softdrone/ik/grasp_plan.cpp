#include "softdrone/ik/grasp_plan.hpp"

#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "softdrone/io/input_error.hpp"
#include "softdrone/io/json_reader.hpp"
#include "softdrone/trajectory/trajectory_spec.hpp"

namespace softdrone::ik {
namespace {

std::string mm(double metres) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f mm", metres * 1e3);
  return buffer;
}

std::string metres(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f m", value);
  return buffer;
}

// The min-snap trajectory of FILE (softdrone trajectory's input) sampled every millisecond, so
// the Hermite interpolation between samples is within ~1e-9 m of the polynomial.
DroneTrajectory min_snap_trajectory(const std::filesystem::path& file) {
  const PiecewisePolynomial p = solve_trajectory_spec(load_trajectory_spec(file), file).trajectory;
  const double t0 = p.start_time(), t1 = p.end_time();
  const int n = std::max(2, static_cast<int>(std::ceil((t1 - t0) / 1e-3)) + 1);
  std::vector<double> times(static_cast<std::size_t>(n));
  Eigen::MatrixXd positions(n, 3), velocities(n, 3);
  for (int k = 0; k < n; ++k) {
    const double t = k + 1 == n ? t1 : t0 + (t1 - t0) * k / (n - 1);
    times[static_cast<std::size_t>(k)] = t;
    positions.row(k) = p.evaluate(t, 0).head<3>().transpose();
    velocities.row(k) = p.evaluate(t, 1).head<3>().transpose();
  }
  return DroneTrajectory(std::move(times), std::move(positions), std::move(velocities));
}

}  // namespace

const char* to_string(GraspPlanStatus status) {
  switch (status) {
    case GraspPlanStatus::converged:
      return "converged";
    case GraspPlanStatus::solvable_edge:
      return "solvable_edge";
    case GraspPlanStatus::ik_failed:
      break;
  }
  return "ik_failed";
}

GraspPlanSpec load_grasp_plan(const std::filesystem::path& path) {
  JsonReader r = JsonReader::from_file(path);
  GraspPlanSpec s;
  s.file = path;
  s.design_path = r.path("design");
  s.design = load_finger_design(s.design_path);
  if (r.has("scene")) s.scene_path = r.path("scene");
  if (r.has("rom")) {
    if (!s.scene_path)
      throw InputError(path, "rom", "a reduced model needs the plan's \"scene\" (its finger)");
    s.rom_path = r.path_or_keyword("rom", "auto");  // a file or "auto" (docs/rom.md)
  }
  if (s.design.finger_count != 4) {
    throw InputError(s.design_path, "placement.finger_count",
                     "the grasp plan needs the four-finger gripper (allowed: 4), got " +
                         std::to_string(s.design.finger_count));
  }
  const auto& t = s.design.tendons;
  // The byte stream carries 0-255 mm; a design whose winch travel leaves that range could
  // produce setpoints that would have to be wrapped.
  if (t.rest_length_min < 0.0 || t.rest_length_max > 0.2555) {
    throw InputError(s.design_path, "tendons.rest_length_max_m",
                     "winch travel [" + mm(t.rest_length_min) + ", " + mm(t.rest_length_max) +
                         "] leaves the 0-255 mm a setpoint byte can carry");
  }
  s.target = r.vector3("target_m");
  s.grasp_time = r.number("grasp_time_s", Range::positive());
  s.final_time = r.number_or("final_time_s", s.grasp_time + 1.0,
                             Range::closed(s.grasp_time, std::numeric_limits<double>::max()));
  JsonReader traj = r.object("trajectory");
  const int given =
      int(traj.has("csv")) + int(traj.has("straight_line")) + int(traj.has("min_snap"));
  if (given != 1) {
    traj.fail("csv",
              "give exactly one of \"csv\" (a t,x,y,z,vx,vy,vz file), \"min_snap\" (a "
              "trajectory file of softdrone trajectory) or \"straight_line\"");
  }
  if (traj.has("min_snap") || traj.has("csv")) {
    // A file's trajectory (the straight line is built over [0, t_g]) must cover the grasp.
    const std::string key = traj.has("min_snap") ? "min_snap" : "csv";
    s.trajectory =
        std::make_shared<DroneTrajectory>(key == "min_snap" ? min_snap_trajectory(traj.path(key))
                                                            : load_trajectory_csv(traj.path(key)));
    if (s.trajectory->start_time() > 0.0 || s.trajectory->end_time() < s.grasp_time) {
      traj.fail(key, "the trajectory must cover [0, grasp_time_s] = [0, " +
                         std::to_string(s.grasp_time) + "] s");
    }
  } else {
    JsonReader line = traj.object("straight_line");
    const Eigen::Vector3d start = line.vector3("start_m");
    const Eigen::Vector3d end = line.vector3("end_m");
    line.finish();
    s.trajectory =
        std::make_shared<DroneTrajectory>(DroneTrajectory::straight_line(start, end, s.grasp_time));
  }
  traj.finish();
  s.approach_objective = objective_from_string(
      r.one_of_or("approach_objective", "approach-c2", {"approach-c1", "approach-c2"}));
  s.method = ik_method_from_string(r.one_of_or("method", "ipopt", ik_method_names()));
  s.strategy =
      ik_strategy_from_string(r.one_of_or("strategy", "trust-region", {"trust-region", "direct"}));
  const Range travel = Range::closed(t.rest_length_min, t.rest_length_max);
  if (r.has("initial_rest_lengths_m")) {
    const auto l = r.numbers("initial_rest_lengths_m", travel);
    if (l.size() != 4) {
      r.fail("initial_rest_lengths_m", "needs the four coupled rest lengths (m)");
    }
    s.initial_rest_lengths = Eigen::Vector4d(l[0], l[1], l[2], l[3]);
  } else {
    // The thesis' calibrated lengths (Sec. 4.1.2), clamped into the design's travel.
    s.initial_rest_lengths = Eigen::Vector4d(0.190, 0.190, 0.208, 0.208)
                                 .cwiseMax(t.rest_length_min)
                                 .cwiseMin(t.rest_length_max);
  }
  s.leading_offset =
      r.number_or("leading_offset_m", 0.5 * s.design.palm_width, Range::non_negative());
  s.inertial_load = r.boolean_or("inertial_load", true);
  s.stream_rate_hz = r.number_or("stream_rate_hz", 50.0, Range::closed(0.1, 10000.0));
  s.schedule_rate_hz = r.number_or("schedule_rate_hz", 100.0, Range::closed(0.1, 100000.0));
  s.vtu_frames = r.integer_or("vtu_frames", 25, 2, 1000);
  s.max_iterations = r.integer_or("max_iterations", 200, 1, 100000);
  s.winch_speed = r.number_or("winch_speed_m_s", 0.0, Range::non_negative());
  r.finish();
  // Reach: no fingertip can be farther from the palm centre than half the palm plus a finger.
  const double reach = 0.5 * s.design.palm_width + s.design.length;
  const double distance = (s.target - s.trajectory->position(s.grasp_time)).norm();
  if (distance > reach) {
    throw InputError(path, "target_m",
                     "the target is unreachable: " + metres(distance) +
                         " from the gripper at t_g, beyond its reach of " + metres(reach) +
                         " (half the palm plus a finger)");
  }
  return s;
}

ApproachTime find_approach_time(const DroneTrajectory& trajectory, const Eigen::Vector3d& target,
                                double leading_offset, double t_g,
                                const std::filesystem::path& file) {
  ApproachTime out;
  Eigen::Vector3d d = trajectory.velocity(t_g);
  d.z() = 0.0;
  if (d.norm() < 1e-9) {
    d = trajectory.position(t_g) - trajectory.position(0.0);
    d.z() = 0.0;
  }
  if (d.norm() < 1e-9) {
    throw InputError(file, "trajectory",
                     "the drone does not move horizontally, so no fingers lead and t_a is "
                     "undefined");
  }
  d.normalize();
  out.direction = d;
  // Fingers 0, 1 sit on the +x palm edge (level attitude, gripper x = world x).
  out.leading_pair = d.x() >= 0.0 ? 0 : 1;
  const auto h = [&](double t) {
    Eigen::Vector3d r = target - trajectory.position(t);
    r.z() = 0.0;
    return d.dot(r) - leading_offset;
  };
  const double h0 = h(0.0), hg = h(t_g);
  if (!(h0 > 0.0)) {
    throw InputError(file, "trajectory",
                     "t_a outside [0, t_g]: at t = 0 the leading fingers' base is already " +
                         metres(-h0) + " past the target");
  }
  // First sign change on a grid, then TOMS 748 inside it.
  const int samples = 256;
  double a = 0.0, fa = h0, b = t_g, fb = hg;
  bool bracketed = false;
  for (int k = 1; k <= samples; ++k) {
    const double tk = t_g * k / samples;
    const double fk = h(tk);
    if (fk <= 0.0) {
      b = tk;
      fb = fk;
      bracketed = true;
      break;
    }
    a = tk;
    fa = fk;
  }
  if (!bracketed) {
    throw InputError(file, "trajectory",
                     "t_a outside [0, t_g]: the leading fingers' base is still " + metres(hg) +
                         " short of the target at t_g");
  }
  if (fb == 0.0) {
    out.t_a = b;
    return out;
  }
  std::uintmax_t iterations = 100;
  const auto root = boost::math::tools::toms748_solve(
      h, a, b, fa, fb, boost::math::tools::eps_tolerance<double>(48), iterations);
  out.t_a = 0.5 * (root.first + root.second);
  out.iterations = static_cast<int>(iterations);
  if (!(out.t_a > 0.0 && out.t_a < t_g)) {
    throw InputError(file, "trajectory", "t_a outside (0, t_g)");
  }
  return out;
}

BaseState base_state_at(const DroneTrajectory& trajectory, double t, bool inertial_load) {
  BaseState b;
  b.pose.translation() = trajectory.position(t);
  if (inertial_load) b.acceleration = trajectory.acceleration(t);
  return b;
}

double winch_approach_time(const Eigen::Vector4d& initial, const Eigen::Vector4d& approach,
                           const Eigen::Vector4d& grasp, double t_a, double t_g, double v,
                           const std::filesystem::path& file) {
  const double closing = (grasp - approach).cwiseAbs().maxCoeff() / v;
  const double opening = (approach - initial).cwiseAbs().maxCoeff() / v;
  const double at = std::min(t_a, t_g - closing);
  if (!(at > 0.0) || at < opening) {
    char buffer[256];
    std::snprintf(buffer, sizeof buffer,
                  "winches of %.3g m/s need %.3f s to open to l*(t_a) and %.3f s to close to "
                  "l*(t_g): more than t_g = %.3f s",
                  v, opening, closing, t_g);
    throw InputError(file, "winch_speed_m_s", buffer);
  }
  return at;
}

GraspPlan plan_grasp(const GraspPlanSpec& spec, FingertipModel& model) {
  const auto start = std::chrono::steady_clock::now();
  if (model.num_rest_lengths() != 4) {
    throw InputError(spec.file, "scene",
                     "the grasp plan needs four coupled rest lengths; the model has " +
                         std::to_string(model.num_rest_lengths()));
  }
  GraspPlan plan;
  plan.approach_time = find_approach_time(*spec.trajectory, spec.target, spec.leading_offset,
                                          spec.grasp_time, spec.file);
  plan.approach_base = base_state_at(*spec.trajectory, plan.approach_time.t_a, spec.inertial_load);
  plan.grasp_base = base_state_at(*spec.trajectory, spec.grasp_time, spec.inertial_load);

  IkOptions options;
  options.method = spec.method;
  options.strategy = spec.strategy;
  options.max_iterations = spec.max_iterations;
  IkProblem p;
  p.target = spec.target;
  p.lower = Eigen::Vector4d::Constant(spec.design.tendons.rest_length_min);
  p.upper = Eigen::Vector4d::Constant(spec.design.tendons.rest_length_max);
  // l*(t_a): the approach objective at the pose at t_a, from the initial lengths.
  p.objective = spec.approach_objective;
  p.base = plan.approach_base;
  p.initial_rest_lengths = spec.initial_rest_lengths;
  plan.approach = solve_tendon_ik(model, p, options);
  // l*(t_g): C_grasp at the pose at t_g, also from the initial lengths. Sec. 2.2.1 and 2.3.3
  // solve the two as separate problems ("similarly, we compute optimal tendon lengths for time
  // t_g"), each from the initial actuation l-bar of Sec. 2.2.2; l*(t_a) is no start for it
  // either: C2 opens the fingers until their flexors are slack, where C_grasp is flat
  // (docs/ik.md), so a grasp started there never closes them.
  p.objective = IkObjective::grasp;
  p.base = plan.grasp_base;
  p.initial_rest_lengths = spec.initial_rest_lengths;
  plan.grasp = solve_tendon_ik(model, p, options);

  plan.status = plan.approach.converged() && plan.grasp.converged() ? GraspPlanStatus::converged
                : plan.approach.usable() && plan.grasp.usable()     ? GraspPlanStatus::solvable_edge
                                                                    : GraspPlanStatus::ik_failed;
  plan.approach_setpoint_time =
      spec.winch_speed > 0.0
          ? winch_approach_time(spec.initial_rest_lengths, plan.approach.rest_lengths,
                                plan.grasp.rest_lengths, plan.approach_time.t_a, spec.grasp_time,
                                spec.winch_speed, spec.file)
          : plan.approach_time.t_a;
  plan.schedule.emplace(spec.initial_rest_lengths, plan.approach.rest_lengths,
                        plan.grasp.rest_lengths, plan.approach_setpoint_time, spec.grasp_time,
                        spec.final_time);
  plan.j_tendon = plan.schedule->max_rate();
  plan.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return plan;
}

}  // namespace softdrone::ik
