#include "softdrone/control/simulator.hpp"

#include <omp.h>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>

#include "softdrone/control/so3.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {

const char* to_string(SimulationStatus status) {
  switch (status) {
    case SimulationStatus::ok:
      return "ok";
    case SimulationStatus::diverged:
      return "diverged";
    case SimulationStatus::cancelled:
      return "cancelled";
  }
  return "unknown";
}

LoadModel point_mass_load(double mass, const Eigen::Vector3d& c) {
  LoadModel load;
  load.name = "point_mass";
  load.shareable = true;
  load.mass = mass;
  load.inertia = mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  load.wrench = [mass, c](const LoadInput& in) {
    LoadWrench w;
    w.torque = mass * c.cross(in.state.rotation.transpose() * (in.gravity - in.acceleration));
    return w;
  };
  load.points_body = c.transpose();
  return load;
}

double decay_time(const std::vector<double>& time, const std::vector<double>& error,
                  double fraction) {
  if (error.empty()) return std::numeric_limits<double>::quiet_NaN();
  double ref = error.front();
  if (!(ref > 0.0)) {
    for (double e : error) ref = std::max(ref, e);
  }
  if (!(ref > 0.0)) return time.front();
  const double level = fraction * ref;
  if (error.back() > level) return std::numeric_limits<double>::quiet_NaN();
  std::size_t i = error.size();
  while (i > 0 && error[i - 1] <= level) --i;
  return time[i == error.size() ? error.size() - 1 : i];
}

std::function<FlatReference(double)> setpoint_reference(const Eigen::Vector3d& position,
                                                        double yaw) {
  return [position, yaw](double) {
    FlatReference r;
    r.position = position;
    r.heading = heading_from_yaw(yaw, 0.0, 0.0);
    return r;
  };
}

std::function<FlatReference(double)> lee2010_case1_reference() {
  return [](double t) {
    const double w = std::numbers::pi;
    const double s = std::sin(w * t), c = std::cos(w * t);
    FlatReference r;
    r.position = {0.4 * t, 0.4 * s, 0.6 * c};
    r.velocity = {0.4, 0.4 * w * c, -0.6 * w * s};
    r.acceleration = {0.0, -0.4 * w * w * s, -0.6 * w * w * c};
    r.jerk = {0.0, -0.4 * w * w * w * c, 0.6 * w * w * w * s};
    r.snap = {0.0, 0.4 * w * w * w * w * s, 0.6 * w * w * w * w * c};
    r.heading = heading_from_yaw(w * t, w, 0.0);
    return r;
  };
}

std::function<FlatReference(double)> trajectory_reference(const PiecewisePolynomial& trajectory) {
  return [trajectory](double t) {
    const Eigen::Vector4d p = trajectory.evaluate(t, 0), v = trajectory.evaluate(t, 1),
                          a = trajectory.evaluate(t, 2), j = trajectory.evaluate(t, 3),
                          s = trajectory.evaluate(t, 4);
    FlatReference r;
    r.position = p.head<3>();
    r.velocity = v.head<3>();
    r.acceleration = a.head<3>();
    r.jerk = j.head<3>();
    r.snap = s.head<3>();
    r.heading = heading_from_yaw(p(3), v(3), a(3));
    return r;
  };
}

RigidBodyState nominal_state(const FlatReference& ref, const RigidBodyParams& model) {
  const AttitudeReference att =
      flat_attitude(model.mass, model.gravity, ref.acceleration, ref.jerk, ref.snap, ref.heading);
  RigidBodyState s;
  s.position = ref.position;
  s.velocity = ref.velocity;
  s.rotation = att.rotation;
  s.angular_velocity = att.angular_velocity;
  return s;
}

namespace {

void check_config(const SimulationConfig& cfg) {
  if (!(cfg.duration > 0.0)) throw InputError("", "duration", "must be > 0 s");
  if (!(cfg.time_step > 0.0)) throw InputError("", "time_step", "must be > 0 s");
  if (cfg.control_rate_hz < 0.0) throw InputError("", "control_rate_hz", "must be >= 0");
  if (!cfg.reference) throw InputError("", "reference", "is missing");
}

// The base plus the lumped load.
RigidBodyParams plant_of(const SimulationConfig& cfg) {
  RigidBodyParams plant = cfg.body;
  plant.mass += cfg.load.mass;
  plant.inertia += cfg.load.inertia;
  return plant;
}

// What the controller's model holds when it knows the load: the plant plus a carried load.
RigidBodyParams controller_model_of(const SimulationConfig& cfg) {
  RigidBodyParams model = plant_of(cfg);
  model.mass += cfg.load.carried_mass;
  model.inertia += cfg.load.carried_inertia;
  return model;
}

// The control period, its RK4 substeps of length H, and the number of control steps.
struct StepSchedule {
  bool continuous = false;  // control inside every RK4 stage (control_rate_hz 0)
  double period = 0.0;
  int substeps = 1;
  double h = 0.0;
  long ticks = 0;
};

StepSchedule step_schedule(const SimulationConfig& cfg) {
  StepSchedule p;
  p.continuous = cfg.control_rate_hz == 0.0;
  p.period = p.continuous ? cfg.time_step : 1.0 / cfg.control_rate_hz;
  p.substeps =
      p.continuous ? 1 : std::max(1, static_cast<int>(std::ceil(p.period / cfg.time_step - 1e-9)));
  p.h = p.period / p.substeps;
  p.ticks = static_cast<long>(std::llround(cfg.duration / p.period));
  return p;
}

// The recorded matrices sized for N control steps.
void size_result(SimulationResult& res, Eigen::Index n) {
  res.position.resize(n, 3);
  res.velocity.resize(n, 3);
  res.rotation.resize(n, 9);
  res.angular_velocity.resize(n, 3);
  res.desired_position.resize(n, 3);
  res.desired_velocity.resize(n, 3);
  res.rotor_forces.resize(n, 4);
  res.force_estimate.resize(n, 3);
  res.torque_estimate.resize(n, 3);
  res.load_force.setZero(n, 3);
  res.load_torque.setZero(n, 3);
}

// Trims the matrices to the ROWS recorded and sets the summary errors.
void finish_result(SimulationResult& res, Eigen::Index rows) {
  const auto conserve = [rows](Eigen::MatrixXd& m) { m.conservativeResize(rows, m.cols()); };
  for (auto* m : {&res.position, &res.velocity, &res.rotation, &res.angular_velocity,
                  &res.desired_position, &res.desired_velocity, &res.rotor_forces,
                  &res.force_estimate, &res.torque_estimate, &res.load_force, &res.load_torque}) {
    conserve(*m);
  }
  res.final_position_error = res.error_position.back();
  res.max_position_error = 0.0;
  for (double e : res.error_position) res.max_position_error = std::max(res.max_position_error, e);
  res.decay_95_time = decay_time(res.time, res.error_position);
}

void record_load_solve(SimulationResult& res, const LoadSolveInfo& solve) {
  ++res.load_solves;
  if (!solve.converged) ++res.load_failed_solves;
  res.load_worst_residual = std::max(res.load_worst_residual, solve.residual);
  res.load_iterations.push_back(solve.iterations);
  res.load_converged.push_back(solve.converged ? 1 : 0);
  res.load_residual.push_back(solve.residual);
  res.load_seconds.push_back(solve.seconds);
}

// One closed-loop run: controller, rotor allocation, load wrench (held over the control
// period) and RK4 integration of the plant (2.17).
class ClosedLoop {
 public:
  explicit ClosedLoop(const SimulationConfig& cfg)
      : m_cfg(cfg),
        m_plant(plant_of(cfg)),
        m_model(cfg.controller_knows_load ? controller_model_of(cfg) : cfg.body),
        m_geometric(m_model, cfg.gains),
        m_adaptive(m_model, cfg.gains, cfg.adaptive),
        m_steps(step_schedule(cfg)) {}

  SimulationResult run();

 private:
  // ACCEL: the measured base acceleration (from the last step; empty inside RK4 stages, where
  // the controller falls back to its model).
  ControlOutput control(const RigidBodyState& s, const FlatReference& ref,
                        const std::optional<Eigen::Vector3d>& accel) const;
  void record(double t, const RigidBodyState& s, const FlatReference& ref, const ControlOutput& out,
              const RotorCommand& cmd);
  // The inputs held over the control period, with the load's wrench evaluated at (T, S).
  BodyInputs held_inputs(const RotorCommand& cmd, double t, const RigidBodyState& s);
  // Integrates S over one control period from T and updates the measured acceleration.
  void advance(double t, RigidBodyState& s, const BodyInputs& u);

  const SimulationConfig& m_cfg;
  const RigidBodyParams m_plant;
  const RigidBodyParams m_model;
  GeometricController m_geometric;
  AdaptiveGeometricController m_adaptive;
  const StepSchedule m_steps;
  SimulationResult m_res;
  Eigen::Index m_rows = 0;
  Eigen::Vector3d m_accel = Eigen::Vector3d::Zero();
  Eigen::Vector3d m_filtered_accel = Eigen::Vector3d::Zero();  // what the controller sees
  bool m_filter_started = false;
  // Feeds m_accel (after a period of length DT) through the low-pass filter.
  void filter_acceleration(double dt);
};

void ClosedLoop::filter_acceleration(double dt) {
  if (!(m_cfg.acceleration_filter_hz > 0.0) || !m_filter_started) {
    m_filtered_accel = m_accel;
    m_filter_started = true;
    return;
  }
  const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * m_cfg.acceleration_filter_hz * dt);
  m_filtered_accel += alpha * (m_accel - m_filtered_accel);
}

ControlOutput ClosedLoop::control(const RigidBodyState& s, const FlatReference& ref,
                                  const std::optional<Eigen::Vector3d>& accel) const {
  switch (m_cfg.controller) {
    case ControllerType::adaptive:
      return m_adaptive.compute(s, ref, accel);
    case ControllerType::feedforward:
      return m_geometric.feedforward(s, ref);
    case ControllerType::geometric:
    default: {
      ControlBias bias;
      bias.measured_acceleration = accel;
      return m_geometric.compute(s, ref, bias);
    }
  }
}

void ClosedLoop::record(double t, const RigidBodyState& s, const FlatReference& ref,
                        const ControlOutput& out, const RotorCommand& cmd) {
  SimulationResult& res = m_res;
  const Eigen::Index row = m_rows++;
  res.time.push_back(t);
  res.position.row(row) = s.position.transpose();
  res.velocity.row(row) = s.velocity.transpose();
  for (int i = 0; i < 9; ++i) res.rotation(row, i) = s.rotation(i / 3, i % 3);
  res.angular_velocity.row(row) = s.angular_velocity.transpose();
  res.desired_position.row(row) = ref.position.transpose();
  res.desired_velocity.row(row) = ref.velocity.transpose();
  res.rotor_forces.row(row) = cmd.forces.transpose();
  res.force_estimate.row(row) = m_adaptive.force_estimate().transpose();
  res.torque_estimate.row(row) = m_adaptive.torque_estimate().transpose();
  res.error_position.push_back(out.e_p.norm());
  res.error_velocity.push_back(out.e_v.norm());
  res.error_rotation.push_back(out.e_r.norm());
  res.error_omega.push_back(out.e_omega.norm());
  res.thrust.push_back(cmd.thrust);
  res.saturated.push_back(cmd.saturated);
  if (cmd.saturated > 0) ++res.saturated_steps;
}

BodyInputs ClosedLoop::held_inputs(const RotorCommand& cmd, double t, const RigidBodyState& s) {
  BodyInputs u;
  u.thrust = cmd.thrust;
  u.torque = cmd.torque;
  u.external_force = m_cfg.disturbance_force;
  u.external_torque = m_cfg.disturbance_torque;
  if (m_cfg.load.wrench) {
    LoadInput in;
    in.t = t;
    in.state = s;
    in.acceleration = m_accel;
    in.gravity = m_plant.gravity;
    const LoadWrench w = m_cfg.load.wrench(in);
    u.external_force += w.force;
    u.external_torque += w.torque;
    m_res.load_force.row(m_rows - 1) = w.force.transpose();
    m_res.load_torque.row(m_rows - 1) = w.torque.transpose();
    if (w.solve.solved) record_load_solve(m_res, w.solve);
  }
  return u;
}

void ClosedLoop::advance(double t, RigidBodyState& s, const BodyInputs& u) {
  if (m_steps.continuous) {
    // Control inside every RK4 stage: the controller sees the stage state and time.
    auto rate = [&](double tt, const RigidBodyState& x) {
      const ControlOutput o = control(x, m_cfg.reference(tt), std::nullopt);
      const RotorCommand c = allocate_rotors(m_cfg.rotors, o.thrust, o.torque);
      BodyInputs v = u;
      v.thrust = c.thrust;
      v.torque = c.torque;
      return rigid_body_rate(m_plant, x, v);
    };
    StateRate k4;
    s = rk4_step(rate, t, s, m_steps.h, &k4);
    m_accel = k4.acceleration;
  } else {
    for (int i = 0; i < m_steps.substeps; ++i) s = rk4_step(m_plant, s, u, m_steps.h);
    m_accel = rigid_body_rate(m_plant, s, u).acceleration;
  }
  filter_acceleration(m_steps.period);
}

SimulationResult ClosedLoop::run() {
  size_result(m_res, static_cast<Eigen::Index>(m_steps.ticks + 1));
  RigidBodyState s = m_cfg.initial;
  for (long k = 0; k <= m_steps.ticks; ++k) {
    const double t = static_cast<double>(k) * m_steps.period;
    const FlatReference ref = m_cfg.reference(t);
    const ControlOutput out =
        control(s, ref,
                k == 0 || m_steps.continuous ? std::nullopt
                                             : std::optional<Eigen::Vector3d>(m_filtered_accel));
    const RotorCommand cmd = allocate_rotors(m_cfg.rotors, out.thrust, out.torque);
    record(t, s, ref, out, cmd);
    if (!std::isfinite(out.e_p.norm()) || out.e_p.norm() > m_cfg.divergence_limit) {
      m_res.status = SimulationStatus::diverged;
      break;
    }
    if (k == m_steps.ticks) break;
    if (m_cfg.cancel && m_cfg.cancel()) {
      m_res.status = SimulationStatus::cancelled;
      break;
    }
    const BodyInputs u = held_inputs(cmd, t, s);
    advance(t, s, u);
    if (m_cfg.controller == ControllerType::adaptive) m_adaptive.adapt(out, m_steps.period);
  }
  finish_result(m_res, m_rows);
  return std::move(m_res);
}

}  // namespace

SimulationResult simulate(const SimulationConfig& cfg) {
  check_config(cfg);
  return ClosedLoop(cfg).run();
}

std::vector<SimulationResult> simulate_all(const std::vector<SimulationConfig>& configs,
                                           const std::function<void()>& advance) {
  const auto n = static_cast<int>(configs.size());
  bool side_by_side = n > 1;
  for (const SimulationConfig& c : configs)
    side_by_side =
        side_by_side && (!c.load.wrench || c.load.shareable || (c.load.copy && !c.load.report));
  // Inside an enclosing parallel region (a study's samples) the runs stay on its thread.
  const int workers = side_by_side && omp_get_level() == 0 ? std::min(n, omp_get_max_threads()) : 1;
  // Worker 0 flies on the configs' own loads, the others each on a copy (made here, serially).
  std::vector<LoadModel> loads(static_cast<std::size_t>(workers));
  for (int w = 1; w < workers; ++w) {
    const LoadModel& own = configs[static_cast<std::size_t>(w)].load;
    if (own.wrench && !own.shareable) loads[static_cast<std::size_t>(w)] = own.copy();
  }
  std::vector<SimulationResult> results(configs.size());
  std::vector<std::exception_ptr> errors(configs.size());
#pragma omp parallel for schedule(static, 1) num_threads(workers) if (workers > 1)
  for (int w = 0; w < workers; ++w) {
    for (int k = w; k < n; k += workers) {
      try {
        SimulationConfig c = configs[static_cast<std::size_t>(k)];
        if (loads[static_cast<std::size_t>(w)].wrench) c.load = loads[static_cast<std::size_t>(w)];
        results[static_cast<std::size_t>(k)] = simulate(c);
      } catch (...) {
        errors[static_cast<std::size_t>(k)] = std::current_exception();
      }
      if (advance) {
#pragma omp critical(softdrone_simulate_all_advance)
        advance();
      }
    }
  }
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return results;
}

}  // namespace softdrone
