#include "control/simulator_fem_load.hpp"

#include <gtest/gtest.h>

#include "mesh/structured_box_mesh.hpp"

namespace softdrone {
namespace {

// Four box fingers (2 x 2 x 12 cm) hanging from a palm at +-5 cm, pinned at their tops: a
// coarse stand-in for the gripper that keeps the test fast.
FemScene box_gripper(double youngs_modulus, double density, double tolerance = 1e-9) {
  FemScene scene;
  scene.material.youngs_modulus = youngs_modulus;
  scene.material.poisson_ratio = 0.25;
  scene.material.density = density;
  scene.solver.tolerance = tolerance;  // relative force residual
  const Eigen::Vector2d places[4] = {{0.05, 0.0}, {0.0, 0.05}, {-0.05, 0.0}, {0.0, -0.05}};
  for (const auto& c : places) {
    FemBody body;
    body.mesh = structured_box_mesh({0.02, 0.02, 0.12}, {1, 1, 4});
    body.mesh.nodes.rowwise() += Eigen::RowVector3d(c.x() - 0.01, c.y() - 0.01, -0.12);
    for (Eigen::Index i = 0; i < body.mesh.nodes.rows(); ++i) {
      if (body.mesh.nodes(i, 2) > -1e-12) body.pins.push_back(static_cast<int>(i));
    }
    scene.bodies.push_back(std::move(body));
  }
  return scene;
}

TEST(SimulatorFemLoad, PinReactionsCarryTheWeightWithoutTorqueWhenLevel) {
  const FemScene scene = box_gripper(2e4, 250.0);
  const LoadModel load = fem_gripper_load(scene, Eigen::Isometry3d::Identity());
  EXPECT_NEAR(load.mass, 4 * 0.02 * 0.02 * 0.12 * 250.0, 1e-12);
  LoadInput in;
  in.state.position = {0.3, -0.2, 1.0};
  const LoadWrench w = load.wrench(in);
  EXPECT_LT(w.force.norm(), 1e-6 * load.mass * 9.81);  // pins carry exactly m_L g
  // Symmetric gripper: no torque (up to the Kuhn subdivision's slight asymmetry).
  EXPECT_LT(w.torque.norm(), 1e-3 * load.mass * 9.81 * 0.06);
}

TEST(SimulatorFemLoad, StiffGripperTorqueMatchesTheRigidPointMass) {
  const FemScene scene = box_gripper(1e7, 250.0, 1e-8);
  auto stats = std::make_shared<FemLoadStats>();
  const LoadModel fem = fem_gripper_load(scene, Eigen::Isometry3d::Identity(), {}, stats);
  const LoadModel rigid = point_mass_load(fem.mass, Eigen::Vector3d(0.0, 0.0, -0.06));
  LoadInput in;
  in.acceleration = {2.0, 0.0, 1.0};
  const LoadWrench a = fem.wrench(in), b = rigid.wrench(in);
  ASSERT_EQ(stats->failed_solves, 0) << stats->last_failure;
  EXPECT_GT(b.torque.y(), 0.0);
  EXPECT_NEAR(a.torque.y(), b.torque.y(), 1e-2 * std::abs(b.torque.y()));
  EXPECT_LT(a.force.norm(), 1e-4 * fem.mass * 9.81);
}

TEST(SimulatorFemLoad, DroneWithTheFemGripperStillConverges) {
  // Fig. 4-1 with the FEM gripper re-solved at every control step (kept short: each step is a
  // warm-started Newton solve of the four fingers).
  SimulationConfig cfg;
  cfg.reference = setpoint_reference(Eigen::Vector3d(1.0, 0.0, 0.0));
  cfg.duration = 2.5;
  cfg.body.drag = 0.3;
  cfg.rotors.enforce_limits = false;
  auto stats = std::make_shared<FemLoadStats>();
  cfg.load =
      fem_gripper_load(box_gripper(2e5, 250.0, 1e-7), Eigen::Isometry3d::Identity(), {}, stats);
  const SimulationResult r = simulate(cfg);
  ASSERT_EQ(r.status, "ok");
  EXPECT_EQ(stats->solves, 250);
  // Some warm-started solves stop short of the tolerance (the previous wrench is then held);
  // they are counted, not hidden. Still the majority must converge.
  EXPECT_LT(stats->failed_solves, stats->solves / 2) << stats->last_failure;
  EXPECT_LT(r.final_position_error, 1e-2);
  EXPECT_LT(r.decay_95_time, 2.0);
}

TEST(SimulatorFemLoad, LinearScheduleInterpolatesAndHolds) {
  Eigen::MatrixXd l(3, 2);
  l << 0.19, 0.20, 0.16, 0.23, 0.22, 0.19;
  const auto s = linear_schedule({0.0, 1.0, 2.0}, l);
  EXPECT_NEAR(s(-1.0)(0), 0.19, 1e-15);
  EXPECT_NEAR(s(0.5)(1), 0.215, 1e-15);
  EXPECT_NEAR(s(1.5)(0), 0.19, 1e-15);
  EXPECT_NEAR(s(9.0)(1), 0.19, 1e-15);
}

}  // namespace
}  // namespace softdrone
