#include "softdrone/control/adaptive_controller.hpp"

#include <gtest/gtest.h>

#include "softdrone/control/simulator.hpp"

namespace softdrone {
namespace {

SimulationConfig disturbed(ControllerType type) {
  SimulationConfig cfg;
  cfg.controller = type;
  cfg.reference = setpoint_reference(Eigen::Vector3d(1.0, 0.0, 0.0));
  cfg.duration = 15.0;
  cfg.disturbance_force = {0.8, -0.5, 1.0};      // N, world (an unmodelled constant push)
  cfg.disturbance_torque = {0.05, -0.03, 0.02};  // N m, body
  cfg.rotors.enforce_limits = false;             // ideal actuators: isolate the adaptation
  return cfg;
}

TEST(AdaptiveController, CancelsConstantDisturbancesTheGeometricControllerCannot) {
  const SimulationResult g = simulate(disturbed(ControllerType::geometric));
  const SimulationResult a = simulate(disturbed(ControllerType::adaptive));
  ASSERT_EQ(g.status, SimulationStatus::ok);
  ASSERT_EQ(a.status, SimulationStatus::ok);
  // Without adaptation the steady-state error is |Delta_f| / k_p.
  EXPECT_NEAR(g.final_position_error, Eigen::Vector3d(0.8, -0.5, 1.0).norm() / 16.0, 5e-3);
  EXPECT_LT(a.final_position_error, 1e-3);
  EXPECT_LT(a.error_rotation.back(), 1e-3);
  // The estimates converge to the disturbances.
  const Eigen::Index last = a.force_estimate.rows() - 1;
  EXPECT_LT((a.force_estimate.row(last).transpose() - Eigen::Vector3d(0.8, -0.5, 1.0)).norm(),
            1e-2);
  EXPECT_LT((a.torque_estimate.row(last).transpose() - Eigen::Vector3d(0.05, -0.03, 0.02)).norm(),
            1e-2);
}

TEST(AdaptiveController, EstimatesStayInsideTheirBounds) {
  RigidBodyParams model;
  AdaptiveGains gains;
  gains.bound_f = 0.5;
  AdaptiveGeometricController c(model, GeometricGains{}, gains);
  RigidBodyState s;
  s.position = {10.0, 0.0, 0.0};
  FlatReference ref;
  for (int i = 0; i < 100; ++i) c.adapt(c.compute(s, ref), 0.01);
  EXPECT_LE(c.force_estimate().norm(), 0.5 + 1e-12);
}

}  // namespace
}  // namespace softdrone
