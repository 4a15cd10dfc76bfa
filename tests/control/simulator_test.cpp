#include "softdrone/control/simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

TEST(Simulator, DecayTimeIsWhenTheErrorStaysBelowFivePercent) {
  const std::vector<double> t = {0, 1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(decay_time(t, {1.0, 0.5, 0.04, 0.06, 0.01}), 4.0);
  EXPECT_DOUBLE_EQ(decay_time(t, {1.0, 0.5, 0.04, 0.03, 0.01}), 2.0);
  EXPECT_TRUE(std::isnan(decay_time(t, {1.0, 0.5, 0.4, 0.3, 0.2})));
}

TEST(Simulator, StepToTheUnitCircleConvergesAtTheThesisRate) {
  // Fig. 4-1 setup: hover at the origin, target on the unit circle.
  SimulationConfig cfg;
  cfg.reference = setpoint_reference(Eigen::Vector3d(std::cos(0.7), std::sin(0.7), 0.0));
  cfg.duration = 5.0;
  cfg.rotors.enforce_limits = false;  // forces and torques applied directly, as in SOFA
  const SimulationResult r = simulate(cfg);
  ASSERT_EQ(r.status, SimulationStatus::ok);
  EXPECT_LT(r.final_position_error, 1e-3);
  EXPECT_GT(r.decay_95_time, 0.5);
  EXPECT_LT(r.decay_95_time, 2.0);  // thesis: 95% within 1.3 s
  // The thesis gains ask for more roll/pitch torque at the start than rotors >= 0 can give.
  EXPECT_GT(r.saturated_steps, 0);
  EXPECT_LT(r.saturated_steps, 200);
}

TEST(Simulator, ControlRateAndStepAgree) {
  SimulationConfig cfg;
  cfg.reference = setpoint_reference(Eigen::Vector3d(1.0, 0.0, 0.0));
  cfg.duration = 3.0;
  cfg.control_rate_hz = 250.0;
  cfg.rotors.enforce_limits = false;
  const SimulationResult a = simulate(cfg);
  cfg.time_step = 2e-4;
  const SimulationResult b = simulate(cfg);
  EXPECT_EQ(a.time.size(), 751u);
  EXPECT_NEAR(a.error_position[300], b.error_position[300], 1e-6);
}

TEST(Simulator, PointMassLoadStillConvergesAndHeavierIsSlower) {
  auto run = [](double mass) {
    SimulationConfig cfg;
    cfg.reference = setpoint_reference(Eigen::Vector3d(1.0, 0.0, 0.0));
    cfg.duration = 10.0;
    cfg.body.drag = 0.3;
    cfg.rotors.enforce_limits = false;
    cfg.load = point_mass_load(mass, Eigen::Vector3d(0.0, 0.0, -0.1));
    return simulate(cfg);
  };
  const SimulationResult light = run(0.45), heavy = run(45.0);
  ASSERT_EQ(light.status, SimulationStatus::ok);
  ASSERT_EQ(heavy.status, SimulationStatus::ok);
  EXPECT_LT(light.final_position_error, 1e-2);
  EXPECT_LT(heavy.final_position_error, 5e-2);
  EXPECT_GT(heavy.decay_95_time, light.decay_95_time);
}

TEST(Simulator, PointMassTorqueVanishesWhenHangingStraight) {
  const LoadModel load = point_mass_load(2.0, Eigen::Vector3d(0.0, 0.0, -0.1));
  LoadInput in;
  in.acceleration = {0.0, 0.0, 1.0};  // accelerating along b3 only
  EXPECT_LT(load.wrench(in).torque.norm(), 1e-15);
  in.acceleration = {1.0, 0.0, 0.0};  // sideways: the mass lags and tilts the base
  EXPECT_NEAR(load.wrench(in).torque.y(), 2.0 * 0.1 * 1.0, 1e-12);
  EXPECT_NEAR(load.inertia(0, 0), 2.0 * 0.01, 1e-15);
  EXPECT_NEAR(load.inertia(2, 2), 0.0, 1e-15);
}

TEST(Simulator, EnforcedRotorLimitsStillConvergeOnASmallStep) {
  SimulationConfig cfg;
  cfg.reference = setpoint_reference(Eigen::Vector3d(0.2, 0.0, 0.1));
  cfg.duration = 6.0;
  cfg.rotors.max_force = 6.0;
  const SimulationResult r = simulate(cfg);
  ASSERT_EQ(r.status, SimulationStatus::ok);
  EXPECT_LT(r.final_position_error, 1e-3);
  for (Eigen::Index i = 0; i < r.rotor_forces.rows(); ++i) {
    EXPECT_GE(r.rotor_forces.row(i).minCoeff(), 0.0);
    EXPECT_LE(r.rotor_forces.row(i).maxCoeff(), 6.0);
  }
}

// A contact kick (10 N sideways for one control tick, 0.1 N s) reaches the measured acceleration
// the controller differentiates its commanded force with (geometric_controller.hpp). Unfiltered,
// the desired attitude's derivatives spike and the torque command flips the drone (it ends
// metres away); low-pass filtered at 2 Hz the same kick is shrugged off (a constant load still
// passes the filter).
TEST(Simulator, FilteredMeasuredAccelerationRidesOutAKick) {
  auto run = [](double filter_hz) {
    SimulationConfig cfg;
    cfg.reference = setpoint_reference(Eigen::Vector3d::Zero());
    cfg.duration = 2.0;
    cfg.initial = nominal_state(cfg.reference(0.0), cfg.body);
    cfg.acceleration_filter_hz = filter_hz;
    cfg.load.wrench = [](const LoadInput& in) {
      LoadWrench w;
      if (in.t >= 0.5 - 1e-9 && in.t < 0.51 - 1e-9) w.force = Eigen::Vector3d(10.0, 0.0, 0.0);
      return w;
    };
    return simulate(cfg);
  };
  const SimulationResult raw = run(0.0), filtered = run(2.0);
  EXPECT_GT(raw.max_position_error, 1.0);
  ASSERT_EQ(filtered.status, SimulationStatus::ok);
  EXPECT_LT(filtered.max_position_error, 0.05);
  EXPECT_LT(filtered.final_position_error, 0.01);
  EXPECT_LT(filtered.rotor_forces.maxCoeff(), 0.5 * raw.rotor_forces.maxCoeff());
}

TEST(Simulator, RejectsBadConfigurations) {
  SimulationConfig cfg;
  EXPECT_THROW(simulate(cfg), InputError);  // no reference
  cfg.reference = setpoint_reference(Eigen::Vector3d::Zero());
  cfg.duration = 0.0;
  EXPECT_THROW(simulate(cfg), InputError);
}

}  // namespace
}  // namespace softdrone
