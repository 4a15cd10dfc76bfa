#include "softdrone/control/geometric_controller.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "softdrone/control/simulator.hpp"
#include "softdrone/control/so3.hpp"
#include "softdrone/trajectory/min_snap.hpp"

namespace softdrone {
namespace {

Waypoint waypoint(double t, const Eigen::Vector3d& p, bool rest) {
  Waypoint w;
  w.t = t;
  w.fixed.assign(4, {});
  for (int k = 0; k < 3; ++k) w.fixed[0][static_cast<std::size_t>(k)] = p(k);
  if (rest) {
    for (std::size_t d = 1; d < 4; ++d) w.fixed[d] = {0.0, 0.0, 0.0, 0.0};
    w.fixed[0][3] = 0.0;
  }
  return w;
}

// A grasp-like flight: 1.2 m forward and 0.8 m down through a grasp point at 0.5 m/s, yawing.
PiecewisePolynomial grasp_flight() {
  MinSnapProblem p;
  p.waypoints = {waypoint(0.0, {0, 0, 1.5}, true), waypoint(1.5, {0.8, 0.1, 0.9}, false),
                 waypoint(3.0, {1.6, 0.0, 1.1}, true)};
  p.waypoints[1].fixed[1] = {0.5, 0.0, -0.125, std::nullopt};
  p.waypoints.back().fixed[0][3] = 0.6;
  return solve_min_snap(p).trajectory;
}

TEST(GeometricController, AtTheNominalStateErrorsVanishAndFeedbackEqualsFeedForward) {
  RigidBodyParams model;
  const GeometricController c(model, GeometricGains{});
  const auto ref_at = trajectory_reference(grasp_flight());
  for (double t : {0.3, 1.1, 2.4}) {
    const FlatReference ref = ref_at(t);
    const RigidBodyState s = nominal_state(ref, model);
    const ControlOutput fb = c.compute(s, ref);
    const ControlOutput ff = c.feedforward(s, ref);
    EXPECT_LT(fb.e_p.norm() + fb.e_v.norm() + fb.e_r.norm() + fb.e_omega.norm(), 1e-12);
    EXPECT_NEAR(fb.thrust, ff.thrust, 1e-10);
    EXPECT_LT((fb.torque - ff.torque).norm(), 1e-10);
    EXPECT_LT((fb.desired.rotation - s.rotation).norm(), 1e-12);
  }
}

TEST(GeometricController, FeedForwardAloneFliesTheNominalTrajectory) {
  // Flatness check: started on the nominal state, the open-loop thrust and torque from R_d,
  // Omega_d, dOmega_d reproduce the trajectory (only integration error remains).
  SimulationConfig cfg;
  cfg.controller = ControllerType::feedforward;
  cfg.control_rate_hz = 0.0;  // evaluated in every RK4 stage
  cfg.time_step = 1e-3;
  cfg.duration = 3.0;
  cfg.rotors.min_force = -1e9;
  cfg.reference = trajectory_reference(grasp_flight());
  cfg.initial = nominal_state(cfg.reference(0.0), cfg.body);
  const SimulationResult r = simulate(cfg);
  ASSERT_EQ(r.status, SimulationStatus::ok);
  EXPECT_LT(r.max_position_error, 1e-6);
  double max_rot = 0.0;
  for (double e : r.error_rotation) max_rot = std::max(max_rot, e);
  EXPECT_LT(max_rot, 1e-6);
}

TEST(GeometricController, DesiredAngularVelocityIsTheDerivativeOfTheDesiredRotation) {
  // Along a closed-loop flight, Omega_d from the controller's analytic jets matches the
  // finite-difference derivative of R_d when the state follows the model exactly.
  SimulationConfig cfg;
  cfg.control_rate_hz = 0.0;
  cfg.time_step = 1e-4;
  cfg.duration = 0.2;
  cfg.rotors.min_force = -1e9;
  cfg.reference = lee2010_case1_reference();
  cfg.body.mass = 4.34;
  cfg.body.inertia = Eigen::Vector3d(0.0820, 0.0845, 0.1377).asDiagonal();
  const SimulationResult r = simulate(cfg);
  const GeometricController c(cfg.body, cfg.gains);
  auto state_at = [&](Eigen::Index i) {
    RigidBodyState s;
    s.position = r.position.row(i).transpose();
    s.velocity = r.velocity.row(i).transpose();
    for (int k = 0; k < 9; ++k) s.rotation(k / 3, k % 3) = r.rotation(i, k);
    s.angular_velocity = r.angular_velocity.row(i).transpose();
    return s;
  };
  const Eigen::Index i = 1000;
  const ControlOutput o =
      c.compute(state_at(i), cfg.reference(r.time[static_cast<std::size_t>(i)]));
  const ControlOutput op =
      c.compute(state_at(i + 1), cfg.reference(r.time[static_cast<std::size_t>(i + 1)]));
  const ControlOutput om =
      c.compute(state_at(i - 1), cfg.reference(r.time[static_cast<std::size_t>(i - 1)]));
  const Eigen::Matrix3d dr = (op.desired.rotation - om.desired.rotation) / (2 * cfg.time_step);
  EXPECT_LT((o.desired.rotation * hat(o.desired.angular_velocity) - dr).norm(),
            1e-4 * std::max(1.0, dr.norm()));
}

SimulationConfig lee_config() {
  SimulationConfig cfg;  // Lee, Leok & McClamroch 2010, Sec. V
  cfg.body.mass = 4.34;
  cfg.body.inertia = Eigen::Vector3d(0.0820, 0.0845, 0.1377).asDiagonal();
  cfg.rotors.arm_length = 0.315;
  cfg.rotors.torque_coefficient = 8.004e-4;
  cfg.rotors.min_force = -1e9;  // the paper's thrust is unconstrained
  cfg.control_rate_hz = 250.0;
  cfg.time_step = 1e-3;
  return cfg;
}

TEST(GeometricController, ConvergesInLeeCase1) {
  SimulationConfig cfg = lee_config();
  cfg.reference = lee2010_case1_reference();
  cfg.duration = 6.0;
  const SimulationResult r = simulate(cfg);
  ASSERT_EQ(r.status, SimulationStatus::ok);
  EXPECT_NEAR(r.error_position.front(), 0.6, 1e-12);
  EXPECT_LT(r.final_position_error, 1e-2);
  EXPECT_LT(r.error_rotation.back(), 1e-2);
  EXPECT_LT(r.error_omega.back(), 5e-2);
}

TEST(GeometricController, RecoversFromNearlyUpsideDownInLeeCase2) {
  SimulationConfig cfg = lee_config();
  cfg.reference = setpoint_reference(Eigen::Vector3d::Zero());
  cfg.initial.rotation << 1, 0, 0, 0, -0.9995, -0.0314, 0, 0.0314, -0.9995;
  cfg.initial.rotation = orthonormalize(cfg.initial.rotation);
  cfg.duration = 8.0;
  const SimulationResult r = simulate(cfg);
  ASSERT_EQ(r.status, SimulationStatus::ok);
  EXPECT_GT(r.error_rotation.front(), 0.0);
  EXPECT_LT(r.final_position_error, 1e-2);
  EXPECT_LT(r.error_rotation.back(), 1e-3);
  Eigen::Matrix3d rf;
  for (int k = 0; k < 9; ++k) rf(k / 3, k % 3) = r.rotation(r.rotation.rows() - 1, k);
  EXPECT_LT(rotation_error_function(rf, Eigen::Matrix3d::Identity()), 1e-4);
}

}  // namespace
}  // namespace softdrone
