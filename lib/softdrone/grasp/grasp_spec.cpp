#include "softdrone/grasp/grasp_spec.hpp"

#include <cmath>
#include <numbers>

#include "softdrone/control/simulation_spec.hpp"
#include "softdrone/control/simulator_fem_load.hpp"
#include "softdrone/io/hdf5_file.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/json_reader.hpp"
#include "softdrone/scene/scene_file.hpp"

namespace softdrone {
namespace {

BarrierContactOptions read_contact(JsonReader& parent, const std::string& key) {
  BarrierContactOptions c;
  if (auto r = parent.optional_object(key)) {
    c.distance = r->number_or("distance", c.distance, Range::positive());
    c.stiffness = r->number_or("stiffness", c.stiffness, Range::positive());
    c.friction = r->number_or("friction", c.friction, Range::non_negative());
    c.slip_velocity = r->number_or("slip_velocity", c.slip_velocity, Range::positive());
    r->finish();
  }
  return c;
}

AffineBody read_object(JsonReader& o, Eigen::Isometry3d& pose) {
  RigidShape shape;
  shape.kind =
      shape_kind_from_string(o.one_of("shape", {"sphere", "box", "cylinder"}), o.field("shape"));
  const std::vector<double> d = o.numbers("dimensions", Range::positive());
  const std::size_t needed = shape.kind == ShapeKind::sphere ? 1
                             : shape.kind == ShapeKind::box  ? 3
                                                             : 2;
  if (d.size() != needed)
    o.fail("dimensions", std::string("a ") + to_string(shape.kind) + " takes " +
                             std::to_string(needed) + " (m): " +
                             (needed == 1   ? "radius"
                              : needed == 3 ? "half extents x, y, z"
                                            : "radius, half length"));
  shape.dimensions = shape.kind == ShapeKind::sphere ? Eigen::Vector3d(d[0], 0, 0)
                     : shape.kind == ShapeKind::box  ? Eigen::Vector3d(d[0], d[1], d[2])
                                                     : Eigen::Vector3d(d[0], d[0], d[1]);
  if (o.has("density") == o.has("mass"))
    o.fail("mass", "give exactly one of \"density\" and \"mass\"");
  const double density = o.has("density") ? o.number("density", Range::positive())
                                          : o.number("mass", Range::positive()) / shape.volume();
  AffineBody body = AffineBody::from_density(shape, density);
  pose = Eigen::Isometry3d::Identity();
  pose.translation() = o.vector3("position");
  pose.linear() = Eigen::AngleAxisd(o.number_or("yaw_deg", 0.0) * std::numbers::pi / 180.0,
                                    Eigen::Vector3d::UnitZ())
                      .toRotationMatrix();
  o.finish();
  return body;
}

// "plan_schedule": the schedule.h5 of `softdrone plan-grasp` (schedule/t, schedule/rest_lengths).
std::function<Eigen::VectorXd(double)> read_plan_schedule(JsonReader& g, int num_groups) {
  const std::filesystem::path file = g.path("plan_schedule");
  Eigen::MatrixXd t, l;
  try {
    const Hdf5File h5(file, Hdf5File::Mode::read);
    t = h5.read_matrix("schedule/t");
    l = h5.read_matrix("schedule/rest_lengths");
  } catch (const std::exception& e) {
    g.fail("plan_schedule", "cannot read schedule/t and schedule/rest_lengths from " +
                                file.string() + " (" + e.what() + ")");
  }
  std::vector<double> times(t.data(), t.data() + t.size());
  if (times.empty() || l.rows() != static_cast<Eigen::Index>(times.size()) ||
      l.cols() != num_groups)
    g.fail("plan_schedule", "expected one row of " + std::to_string(num_groups) +
                                " rest lengths per time in " + file.string());
  for (std::size_t k = 1; k < times.size(); ++k)
    if (!(times[k] > times[k - 1])) g.fail("plan_schedule", "its times must increase strictly");
  return linear_schedule(times, l);
}

// "rigid": the hinged rigid comparator's angle schedule (degrees, one column per hinge) and servo.
RigidGripperOptions read_rigid_gripper(JsonReader& r) {
  RigidGripperOptions o;
  o.bandwidth_hz = r.number_or("bandwidth_hz", o.bandwidth_hz, Range::positive());
  o.damping_ratio = r.number_or("damping_ratio", o.damping_ratio, Range::non_negative());
  o.max_torque = r.number_or("max_torque", o.max_torque, Range::positive());
  o.angles = read_row_schedule(r, "angles_deg", -1, "hinge angles (deg)", std::numbers::pi / 180.0);
  return o;
}

}  // namespace

GraspTrialSpec load_grasp_trial_spec(const std::filesystem::path& path, FingerMeshCache* meshes) {
  JsonReader root = JsonReader::from_file(path);
  GraspTrialSpec spec;
  const std::filesystem::path flight_file = root.path("simulation");
  const SimulationSpec flight = load_simulation_spec(flight_file);
  if (flight.load_type != "none")
    root.fail("simulation", "the flight's load must be none (the gripper is the trial's)");
  if (!flight.targets.empty()) root.fail("simulation", "one flight, not setpoint targets");
  spec.flight = simulation_runs(flight).front();
  spec.trajectory = flight.trajectory;
  spec.trajectory_file = flight.trajectory_file;
  spec.nominal_start = flight.nominal_start;

  JsonReader g = root.object("gripper");
  spec.gripper = load_fem_scene(g.path("scene"), meshes);
  spec.mount.translation() = g.vector3_or("mount_offset", Eigen::Vector3d::Zero());
  // "youngs_modulus" overrides the scene's material (the stiffer comparator of Figs. 4-3, 4-4).
  spec.gripper.material.youngs_modulus =
      g.number_or("youngs_modulus", spec.gripper.material.youngs_modulus, Range::positive());
  // "rom": the soft fingers' reduced model, a file (relative to the trial) or "auto"
  // (grasp_rom.hpp); it takes the place of the scene's own "rom".
  if (g.has("rom")) spec.gripper.rom = g.path_or_keyword("rom", "auto");
  if (g.has("tendon_schedule") && g.has("plan_schedule"))
    g.fail("plan_schedule", "give at most one of \"tendon_schedule\" and \"plan_schedule\"");
  if (auto r = g.optional_object("rigid")) {
    if (g.has("tendon_schedule") || g.has("plan_schedule"))
      g.fail("rigid", "the rigid gripper follows its angle schedule, not a tendon schedule");
    if (g.has("rom")) g.fail("rom", "the rigid gripper has no reduced model");
    spec.rigid = std::make_shared<RigidGripperOptions>(read_rigid_gripper(*r));
  }
  if (auto s = g.optional_object("tendon_schedule"))
    spec.schedule = read_tendon_schedule(*s, spec.gripper.num_groups);
  if (g.has("plan_schedule")) spec.schedule = read_plan_schedule(g, spec.gripper.num_groups);
  if (g.has("winch_speed_m_s")) {  // the winches wind the schedule's setpoints at a bounded speed
    if (!spec.schedule)
      g.fail("winch_speed_m_s",
             "limits a tendon schedule: give \"tendon_schedule\" or \"plan_schedule\"");
    spec.winch_speed = g.number("winch_speed_m_s", Range::positive());
  }
  g.finish();

  JsonReader o = root.object("object");
  spec.object = read_object(o, spec.object_pose);

  if (auto c = root.optional_object("contact")) {
    spec.dynamics.finger_object = read_contact(*c, "finger_object");
    spec.dynamics.finger_ground = read_contact(*c, "finger_ground");
    spec.dynamics.object_ground = read_contact(*c, "object_ground");
    c->finish();
  }
  if (auto d = root.optional_object("dynamics")) {
    spec.dynamics.time_step = d->number_or("time_step", spec.dynamics.time_step, Range::positive());
    spec.dynamics.integration.scheme = time_scheme_from_string(
        d->one_of_or("scheme", "backward_euler", {"backward_euler", "bdf2"}), d->field("scheme"));
    spec.dynamics.integration.rayleigh_mass =
        d->number_or("rayleigh_mass", 0.0, Range::non_negative());
    spec.dynamics.integration.rayleigh_stiffness =
        d->number_or("rayleigh_stiffness", 0.0, Range::non_negative());
    spec.dynamics.ground_height = d->number_or("ground_height", 0.0);
    d->finish();
  }
  if (auto c = root.optional_object("outcome")) {
    spec.criteria.lift_m = c->number_or("lift_m", spec.criteria.lift_m, Range::positive());
    spec.criteria.held_radius_m =
        c->number_or("held_radius_m", spec.criteria.held_radius_m, Range::positive());
    spec.criteria.knocked_m = c->number_or("knocked_m", spec.criteria.knocked_m, Range::positive());
    spec.criteria.stable_error_m =
        c->number_or("stable_error_m", spec.criteria.stable_error_m, Range::positive());
    c->finish();
  }
  if (auto out = root.optional_object("output")) {
    spec.history_rate_hz =
        out->number_or("history_rate_hz", spec.history_rate_hz, Range::positive());
    out->finish();
  }
  root.finish();
  if (spec.object_pose.translation().z() - spec.dynamics.ground_height <= 0.0)
    throw InputError(path, "object.position", "the object's centre is below the ground");
  return spec;
}

}  // namespace softdrone
