#include "softdrone/control/simulator.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <numbers>

#include "softdrone/control/so3.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {

const char* to_string(SimulationStatus status) {
  return status == SimulationStatus::diverged ? "diverged" : "ok";
}

LoadModel point_mass_load(double mass, const Eigen::Vector3d& c) {
  LoadModel load;
  load.name = "point_mass";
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

SimulationResult simulate(const SimulationConfig& cfg) {
  if (!(cfg.duration > 0.0)) throw InputError("", "duration", "must be > 0 s");
  if (!(cfg.time_step > 0.0)) throw InputError("", "time_step", "must be > 0 s");
  if (cfg.control_rate_hz < 0.0) throw InputError("", "control_rate_hz", "must be >= 0");
  if (!cfg.reference) throw InputError("", "reference", "is missing");

  RigidBodyParams plant = cfg.body;  // base plus the lumped load
  plant.mass += cfg.load.mass;
  plant.inertia += cfg.load.inertia;
  const RigidBodyParams model = cfg.controller_knows_load ? plant : cfg.body;
  GeometricController geometric(model, cfg.gains);
  AdaptiveGeometricController adaptive(model, cfg.gains, cfg.adaptive);

  const bool continuous = cfg.control_rate_hz == 0.0;
  const double period = continuous ? cfg.time_step : 1.0 / cfg.control_rate_hz;
  const int substeps =
      continuous ? 1 : std::max(1, static_cast<int>(std::ceil(period / cfg.time_step - 1e-9)));
  const double h = period / substeps;
  const auto ticks = static_cast<long>(std::llround(cfg.duration / period));

  // ACCEL: the measured base acceleration (from the last step; empty inside RK4 stages, where
  // the controller falls back to its model).
  auto control = [&](const RigidBodyState& s, const FlatReference& ref,
                     const std::optional<Eigen::Vector3d>& accel) {
    switch (cfg.controller) {
      case ControllerType::adaptive:
        return adaptive.compute(s, ref, accel);
      case ControllerType::feedforward:
        return geometric.feedforward(s, ref);
      case ControllerType::geometric:
      default: {
        ControlBias bias;
        bias.measured_acceleration = accel;
        return geometric.compute(s, ref, bias);
      }
    }
  };

  SimulationResult res;
  const auto n = static_cast<Eigen::Index>(ticks + 1);
  res.position.resize(n, 3);
  res.velocity.resize(n, 3);
  res.rotation.resize(n, 9);
  res.angular_velocity.resize(n, 3);
  res.desired_position.resize(n, 3);
  res.desired_velocity.resize(n, 3);
  res.rotor_forces.resize(n, 4);
  res.force_estimate.resize(n, 3);
  res.torque_estimate.resize(n, 3);

  RigidBodyState s = cfg.initial;
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
  double t = 0.0;
  Eigen::Index rows = 0;
  for (long k = 0; k <= ticks; ++k) {
    t = static_cast<double>(k) * period;
    const FlatReference ref = cfg.reference(t);
    const ControlOutput out = control(
        s, ref, k == 0 || continuous ? std::nullopt : std::optional<Eigen::Vector3d>(accel));
    const RotorCommand cmd = allocate_rotors(cfg.rotors, out.thrust, out.torque);
    // Record.
    res.time.push_back(t);
    res.position.row(rows) = s.position.transpose();
    res.velocity.row(rows) = s.velocity.transpose();
    for (int i = 0; i < 9; ++i) res.rotation(rows, i) = s.rotation(i / 3, i % 3);
    res.angular_velocity.row(rows) = s.angular_velocity.transpose();
    res.desired_position.row(rows) = ref.position.transpose();
    res.desired_velocity.row(rows) = ref.velocity.transpose();
    res.rotor_forces.row(rows) = cmd.forces.transpose();
    res.force_estimate.row(rows) = adaptive.force_estimate().transpose();
    res.torque_estimate.row(rows) = adaptive.torque_estimate().transpose();
    res.error_position.push_back(out.e_p.norm());
    res.error_velocity.push_back(out.e_v.norm());
    res.error_rotation.push_back(out.e_r.norm());
    res.error_omega.push_back(out.e_omega.norm());
    res.thrust.push_back(cmd.thrust);
    res.saturated.push_back(cmd.saturated);
    if (cmd.saturated > 0) ++res.saturated_steps;
    ++rows;
    if (!std::isfinite(out.e_p.norm()) || out.e_p.norm() > cfg.divergence_limit) {
      res.status = SimulationStatus::diverged;
      break;
    }
    if (k == ticks) break;

    BodyInputs u;
    u.thrust = cmd.thrust;
    u.torque = cmd.torque;
    u.external_force = cfg.disturbance_force;
    u.external_torque = cfg.disturbance_torque;
    if (cfg.load.wrench) {
      LoadInput in;
      in.t = t;
      in.state = s;
      in.acceleration = accel;
      in.gravity = plant.gravity;
      const LoadWrench w = cfg.load.wrench(in);
      u.external_force += w.force;
      u.external_torque += w.torque;
      if (w.solve.solved) {
        ++res.load_solves;
        if (!w.solve.converged) ++res.load_failed_solves;
        res.load_worst_residual = std::max(res.load_worst_residual, w.solve.residual);
        res.load_iterations.push_back(w.solve.iterations);
        res.load_converged.push_back(w.solve.converged ? 1 : 0);
        res.load_residual.push_back(w.solve.residual);
        res.load_seconds.push_back(w.solve.seconds);
      }
    }
    if (continuous) {
      // Control inside every RK4 stage: the controller sees the stage state and time.
      auto rate = [&](double tt, const RigidBodyState& x) {
        const ControlOutput o = control(x, cfg.reference(tt), std::nullopt);
        const RotorCommand c = allocate_rotors(cfg.rotors, o.thrust, o.torque);
        BodyInputs v = u;
        v.thrust = c.thrust;
        v.torque = c.torque;
        return rigid_body_rate(plant, x, v);
      };
      StateRate k4;
      s = rk4_step(rate, t, s, h, &k4);
      accel = k4.acceleration;
    } else {
      for (int i = 0; i < substeps; ++i) s = rk4_step(plant, s, u, h);
      accel = rigid_body_rate(plant, s, u).acceleration;
    }
    if (cfg.controller == ControllerType::adaptive) adaptive.adapt(out, period);
  }
  const auto conserve = [rows](Eigen::MatrixXd& m) { m.conservativeResize(rows, m.cols()); };
  for (auto* m :
       {&res.position, &res.velocity, &res.rotation, &res.angular_velocity, &res.desired_position,
        &res.desired_velocity, &res.rotor_forces, &res.force_estimate, &res.torque_estimate}) {
    conserve(*m);
  }
  res.final_position_error = res.error_position.back();
  res.max_position_error = 0.0;
  for (double e : res.error_position) res.max_position_error = std::max(res.max_position_error, e);
  res.decay_95_time = decay_time(res.time, res.error_position);
  return res;
}

}  // namespace softdrone
