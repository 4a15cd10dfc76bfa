#include "softdrone/control/simulation_spec.hpp"

#include <numbers>
#include <random>

#include "softdrone/control/simulator_fem_load.hpp"
#include "softdrone/control/so3.hpp"
#include "softdrone/io/json_reader.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "softdrone/trajectory/trajectory_spec.hpp"

namespace softdrone {

namespace {

// Top-level timing: duration, integration step and control rate.
void read_timing(JsonReader& root, SimulationConfig& c) {
  c.duration = root.number_or("duration", 5.0, Range{0.0, 3600.0, true, false});
  c.time_step = root.number_or("time_step", 0.001, Range{0.0, 0.1, true, false});
  c.control_rate_hz = root.number_or("control_rate_hz", 100.0, Range::closed(0.0, 10000.0));
  if (c.control_rate_hz > 0.0 && c.control_rate_hz * c.duration < 1.0) {
    root.fail("control_rate_hz", "gives no control step within the duration");
  }
}

void read_body(JsonReader& body, RigidBodyParams& b) {
  b.mass = body.number_or("mass", b.mass, Range::positive());
  if (body.has("inertia")) {
    const Eigen::Vector3d j = body.vector3("inertia");
    if (j.minCoeff() <= 0.0) body.fail("inertia", "principal moments must be > 0 (kg m^2)");
    if (j(0) + j(1) < j(2) || j(1) + j(2) < j(0) || j(0) + j(2) < j(1)) {
      body.fail("inertia", "violates the triangle inequality of principal moments");
    }
    b.inertia = j.asDiagonal();
  }
  b.drag = body.number_or("drag", 0.0, Range::non_negative());
  b.gravity = body.vector3_or("gravity", b.gravity);
  body.finish();
}

void read_rotors(JsonReader& rotors, RotorConfig& r) {
  r.arm_length = rotors.number_or("arm_length", r.arm_length, Range::positive());
  r.torque_coefficient =
      rotors.number_or("torque_coefficient", r.torque_coefficient, Range::positive());
  r.min_force = rotors.number_or("min_force", r.min_force);
  r.max_force = rotors.number_or("max_force", 1e9);
  if (!(r.max_force > r.min_force)) rotors.fail("max_force", "must be greater than min_force");
  r.enforce_limits = rotors.boolean_or("enforce_limits", true);
  rotors.finish();
}

void read_controller(JsonReader& ctl, SimulationConfig& c) {
  const std::string type =
      ctl.one_of_or("type", "geometric", {"geometric", "adaptive", "feedforward"});
  c.controller = type == "adaptive"      ? ControllerType::adaptive
                 : type == "feedforward" ? ControllerType::feedforward
                                         : ControllerType::geometric;
  c.gains.k_p = ctl.number_or("k_p", c.gains.k_p, Range::non_negative());
  c.gains.k_v = ctl.number_or("k_v", c.gains.k_v, Range::non_negative());
  c.gains.k_r = ctl.number_or("k_r", c.gains.k_r, Range::non_negative());
  c.gains.k_omega = ctl.number_or("k_omega", c.gains.k_omega, Range::non_negative());
  c.gains.scale_with_mass = ctl.boolean_or("scale_with_mass", true);
  c.controller_knows_load = ctl.boolean_or("knows_load", true);
  c.acceleration_filter_hz =
      ctl.number_or("acceleration_filter_hz", c.acceleration_filter_hz, Range::non_negative());
  c.adaptive.gamma_f = ctl.number_or("gamma_f", c.adaptive.gamma_f, Range::non_negative());
  c.adaptive.gamma_tau = ctl.number_or("gamma_tau", c.adaptive.gamma_tau, Range::non_negative());
  c.adaptive.c_f = ctl.number_or("c_f", c.adaptive.c_f, Range::non_negative());
  c.adaptive.c_tau = ctl.number_or("c_tau", c.adaptive.c_tau, Range::non_negative());
  c.adaptive.bound_f = ctl.number_or("bound_f", c.adaptive.bound_f, Range::positive());
  c.adaptive.bound_tau = ctl.number_or("bound_tau", c.adaptive.bound_tau, Range::positive());
  ctl.finish();
}

void read_reference(JsonReader& ref, SimulationSpec& spec) {
  SimulationConfig& c = spec.config;
  spec.reference_type = ref.one_of("type", {"setpoint", "trajectory", "lee2010_case1"});
  if (spec.reference_type == "setpoint") {
    c.reference = setpoint_reference(ref.vector3_or("position", Eigen::Vector3d::Zero()),
                                     ref.number_or("yaw", 0.0));
  } else if (spec.reference_type == "trajectory") {
    const std::filesystem::path file = ref.path("file");
    const TrajectorySpec ts = load_trajectory_spec(file);
    c.reference = trajectory_reference(solve_trajectory_spec(ts, file).trajectory);
    spec.trajectory = ts;
    spec.trajectory_file = file;
  } else {
    c.reference = lee2010_case1_reference();
  }
  ref.finish();
}

// "rotation": 9 numbers, row-major, a rotation to 1e-3 (re-orthonormalised).
Eigen::Matrix3d read_rotation_matrix(JsonReader& init) {
  const std::vector<double> r = init.numbers("rotation");
  if (r.size() != 9) init.fail("rotation", "expected 9 numbers (row-major 3x3)");
  Eigen::Matrix3d m;
  for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = r[static_cast<std::size_t>(i)];
  if ((m.transpose() * m - Eigen::Matrix3d::Identity()).norm() > 1e-3 || m.determinant() < 0) {
    init.fail("rotation", "is not a rotation matrix (R^T R = I, det R = 1, to 1e-3)");
  }
  return orthonormalize(m);
}

// Needs the reference and the body read before (for "nominal").
void read_initial(JsonReader& init, SimulationSpec& spec) {
  SimulationConfig& c = spec.config;
  c.initial.position = init.vector3_or("position", Eigen::Vector3d::Zero());
  c.initial.velocity = init.vector3_or("velocity", Eigen::Vector3d::Zero());
  c.initial.angular_velocity = init.vector3_or("angular_velocity", Eigen::Vector3d::Zero());
  if (init.has("rpy_deg") && init.has("rotation")) {
    init.fail("rotation", "give either rpy_deg or rotation, not both");
  }
  if (init.has("rpy_deg")) {
    const Eigen::Vector3d rpy = init.vector3("rpy_deg") * std::numbers::pi / 180.0;
    c.initial.rotation = rotation_from_rpy(rpy(0), rpy(1), rpy(2));
  } else if (init.has("rotation")) {
    c.initial.rotation = read_rotation_matrix(init);
  }
  spec.nominal_start = init.boolean_or("nominal", false);
  if (spec.nominal_start) {
    RigidBodyParams model = c.body;
    c.initial = nominal_state(c.reference(0.0), model);
  }
  init.finish();
}

}  // namespace

std::function<Eigen::VectorXd(double)> read_row_schedule(JsonReader& sch, const std::string& key,
                                                         int columns, const std::string& what,
                                                         double scale) {
  const std::vector<double> times = sch.numbers("times");
  const nlohmann::json& rows = sch.raw(key);
  if (times.empty() || !rows.is_array() || rows.size() != times.size()) {
    sch.fail(key, "expected one row of " + what + " per time");
  }
  for (std::size_t k = 1; k < times.size(); ++k) {
    if (!(times[k] > times[k - 1])) sch.fail("times", "must increase strictly");
  }
  if (columns < 0) columns = rows[0].is_array() ? static_cast<int>(rows[0].size()) : 0;
  if (columns == 0) sch.fail(key, "row 0 needs at least one value (" + what + ")");
  Eigen::MatrixXd l(static_cast<Eigen::Index>(times.size()), columns);
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!rows[k].is_array() || static_cast<int>(rows[k].size()) != columns) {
      sch.fail(key, "row " + std::to_string(k) + " needs " + std::to_string(columns) + " " + what);
    }
    for (int g = 0; g < columns; ++g) {
      const nlohmann::json& v = rows[k][static_cast<std::size_t>(g)];
      if (!v.is_number()) sch.fail(key, "row " + std::to_string(k) + " holds a non-number");
      l(static_cast<Eigen::Index>(k), g) = scale * v.get<double>();
    }
  }
  sch.finish();
  return linear_schedule(times, l);
}

std::function<Eigen::VectorXd(double)> read_tendon_schedule(JsonReader& sch, int num_groups) {
  return read_row_schedule(sch, "rest_lengths", num_groups, "rest lengths (m)");
}

namespace {

// The quasi-static FEM gripper; BODY is the base (its weight scales the force tolerance).
LoadModel read_fem_load(JsonReader& load, const RigidBodyParams& body, const ModelChoice& model) {
  FemScene scene = load_fem_scene(load.path("scene"));
  // "rom": the reduced model to fly on (a file relative to this file, or "auto"); the command's
  // --rom / --full decide first, the scene's own "rom" last.
  if (load.has("rom")) scene.rom = load.path_or_keyword("rom", kAutoRom);
  scene.rom = chosen_rom(model, scene);
  // "density" overrides the scene's material (Fig. 4-2 flies one gripper at three densities).
  scene.material.density = load.number_or("density", scene.material.density, Range::non_negative());
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.translation() = load.vector3_or("mount_offset", Eigen::Vector3d::Zero());
  std::function<Eigen::VectorXd(double)> schedule;
  if (auto sch = load.optional_object("tendon_schedule")) {
    schedule = read_tendon_schedule(*sch, scene.num_groups);
  }
  // The coupling's accuracy is judged against the base's weight (simulator_fem_load.hpp).
  const double force_scale =
      load.number_or("force_scale_N", body.mass * body.gravity.norm(), Range::non_negative());
  return fem_gripper_load(scene, mount, schedule, nullptr, force_scale);
}

// The point loads' offset from the base CoM (body frame, m).
Eigen::Vector3d read_load_offset(JsonReader& load) {
  return load.vector3_or("offset", Eigen::Vector3d(0.0, 0.0, -0.1));
}

void read_load(JsonReader& load, SimulationSpec& spec, const ModelChoice& model) {
  SimulationConfig& c = spec.config;
  spec.load_type = load.one_of("type", {"none", "point_mass", "rigid_gripper", "fem"});
  if (spec.load_type == "point_mass") {
    c.load = point_mass_load(load.number("mass", Range::positive()), read_load_offset(load));
  } else if (spec.load_type == "rigid_gripper") {
    const double density = load.number("density", Range::positive());
    const double volume = load.number("volume", Range::positive());
    c.load = point_mass_load(density * volume, read_load_offset(load));
    c.load.name = "rigid_gripper";
  } else if (spec.load_type == "fem") {
    c.load = read_fem_load(load, c.body, model);
  }
  load.finish();
}

void read_disturbance(JsonReader& d, SimulationConfig& c) {
  c.disturbance_force = d.vector3_or("force", Eigen::Vector3d::Zero());
  c.disturbance_torque = d.vector3_or("torque", Eigen::Vector3d::Zero());
  d.finish();
}

// COUNT setpoints drawn uniformly on a horizontal circle (seeded, reproducible).
std::vector<Eigen::Vector3d> read_targets(JsonReader& t, const std::string& reference_type) {
  if (reference_type != "setpoint") t.fail("count", "targets need a setpoint reference");
  const int count = t.integer("count", 1, 10000);
  const double radius = t.number_or("radius", 1.0, Range::positive());
  const Eigen::Vector3d center = t.vector3_or("center", Eigen::Vector3d::Zero());
  const int seed = t.integer_or("seed", 1, 0, 1 << 30);
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
  std::vector<Eigen::Vector3d> targets;
  for (int i = 0; i < count; ++i) {
    const double a = angle(rng);
    targets.push_back(center + radius * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0));
  }
  t.finish();
  return targets;
}

}  // namespace

SimulationSpec load_simulation_spec(const std::filesystem::path& path, const ModelChoice& model) {
  JsonReader root = JsonReader::from_file(path);
  SimulationSpec spec;
  SimulationConfig& c = spec.config;
  read_timing(root, c);
  if (auto body = root.optional_object("body")) read_body(*body, c.body);
  if (auto rotors = root.optional_object("rotors")) read_rotors(*rotors, c.rotors);
  if (auto ctl = root.optional_object("controller")) read_controller(*ctl, c);
  JsonReader ref = root.object("reference");
  read_reference(ref, spec);
  if (auto init = root.optional_object("initial")) read_initial(*init, spec);
  if (auto load = root.optional_object("load")) read_load(*load, spec, model);
  if (auto d = root.optional_object("disturbance")) read_disturbance(*d, c);
  if (auto t = root.optional_object("targets"))
    spec.targets = read_targets(*t, spec.reference_type);
  if (auto out = root.optional_object("output")) {
    spec.vtu_stride = out->integer_or("vtu_stride", 10, 1, 1000000);
    out->finish();
  }
  root.finish();
  return spec;
}

std::vector<SimulationConfig> simulation_runs(const SimulationSpec& spec) {
  if (spec.targets.empty()) return {spec.config};
  std::vector<SimulationConfig> runs;
  for (const Eigen::Vector3d& target : spec.targets) {
    SimulationConfig c = spec.config;
    c.reference = setpoint_reference(target);
    runs.push_back(std::move(c));
  }
  return runs;
}

}  // namespace softdrone
