#include "softdrone/grasp/grasp_variation.hpp"

#include <cmath>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

// The fixed value of derivative ORDER of output K at W, if any.
std::optional<double> fixed_value(const Waypoint& w, int order, int k) {
  if (static_cast<int>(w.fixed.size()) <= order) return std::nullopt;
  return w.fixed[static_cast<std::size_t>(order)][static_cast<std::size_t>(k)];
}

double horizontal_speed(const Waypoint& w) {
  const double vx = fixed_value(w, 1, 0).value_or(0.0), vy = fixed_value(w, 1, 1).value_or(0.0);
  return std::hypot(vx, vy);
}

}  // namespace

int grasp_waypoint(const MinSnapProblem& problem) {
  int best = -1;
  double fastest = 0.0;
  for (int i = 1; i + 1 < static_cast<int>(problem.waypoints.size()); ++i) {
    const Waypoint& w = problem.waypoints[static_cast<std::size_t>(i)];
    if (!fixed_value(w, 1, 0) && !fixed_value(w, 1, 1)) continue;
    const double speed = horizontal_speed(w);
    if (best < 0 || speed > fastest) {
      best = i;
      fastest = speed;
    }
  }
  return best;
}

GraspTrialSpec vary_grasp_trial(const GraspTrialSpec& base, const GraspVariation& variation) {
  GraspTrialSpec spec = base;
  if (variation.youngs_modulus) {
    if (!(*variation.youngs_modulus > 0.0))
      throw InputError("grasp study: the Young's modulus must be > 0");
    spec.gripper.material.youngs_modulus = *variation.youngs_modulus;
  }
  if (variation.winch_speed) {
    if (!(*variation.winch_speed > 0.0))
      throw InputError("grasp study: the winch speed must be > 0 (m/s)");
    if (!base.schedule && !base.rigid)
      throw InputError(
          "grasp study: a winch speed needs a trial with a tendon schedule (\"tendon_schedule\" "
          "or \"plan_schedule\")");
    spec.winch_speed = *variation.winch_speed;
  }
  const bool moves_start = variation.start_offset || variation.start_jitter.squaredNorm() > 0.0;
  if (!moves_start && !variation.grasp_speed) return spec;
  if (!base.trajectory)
    throw InputError(
        "grasp study: moving the start or the grasp speed needs a trial whose flight reference "
        "is a trajectory (\"reference\": {\"type\": \"trajectory\"})");
  const std::string where = base.trajectory_file.string();
  TrajectorySpec trajectory = *base.trajectory;
  MinSnapProblem& problem = trajectory.problem;
  if (moves_start) {
    Waypoint& first = problem.waypoints.front();
    if (first.fixed.empty()) first.fixed.resize(1);
    const Eigen::Vector3d object = base.object_pose.translation();
    for (int k = 0; k < 3; ++k) {
      // A NaN component of the offset keeps the trial's own start on that axis.
      const bool moved = variation.start_offset && std::isfinite((*variation.start_offset)[k]);
      const double from = moved ? object[k] + (*variation.start_offset)[k]
                                : fixed_value(first, 0, k).value_or(object[k]);
      first.fixed[0][static_cast<std::size_t>(k)] = from + variation.start_jitter[k];
    }
  }
  if (variation.grasp_speed) {
    const int g = grasp_waypoint(problem);
    if (g < 0)
      throw InputError(where, "waypoints",
                       "no grasp waypoint (an interior waypoint with a fixed velocity) to set "
                       "the grasp speed at");
    Waypoint& w = problem.waypoints[static_cast<std::size_t>(g)];
    const double speed = horizontal_speed(w);
    if (!(speed > 0.0))
      throw InputError(where, "waypoints[" + std::to_string(g) + "].v",
                       "the grasp waypoint's horizontal velocity is zero: no direction to scale");
    const double scale = *variation.grasp_speed / speed;
    for (int k = 0; k < 3; ++k)
      if (auto v = fixed_value(w, 1, k)) w.fixed[1][static_cast<std::size_t>(k)] = scale * *v;
  }
  spec.flight.reference =
      trajectory_reference(solve_trajectory_spec(trajectory, base.trajectory_file).trajectory);
  if (base.nominal_start)
    spec.flight.initial = nominal_state(spec.flight.reference(0.0), spec.flight.body);
  spec.trajectory = trajectory;
  return spec;
}

}  // namespace softdrone
