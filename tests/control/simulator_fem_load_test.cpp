#include "softdrone/control/simulator_fem_load.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <vector>

#include "softdrone/mesh/structured_box_mesh.hpp"
#include "softdrone/scene/scene_file.hpp"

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
  ASSERT_EQ(r.status, SimulationStatus::ok);
  EXPECT_EQ(stats->solves, 250);
  EXPECT_EQ(r.load_solves, 250);
  // Every warm-started solve converges, in a few Newton iterations.
  EXPECT_EQ(stats->failed_solves, 0) << stats->last_failure;
  EXPECT_EQ(r.load_failed_solves, 0);
  EXPECT_LT(stats->newton_iterations, 4 * stats->solves);
  EXPECT_LE(r.load_worst_residual, 1e-7);
  EXPECT_LT(r.final_position_error, 1e-2);
  EXPECT_LT(r.decay_95_time, 2.0);
}

// Setpoint runs with the FEM gripper side by side (each worker on its own copy of the load) fly
// as they do one after another on the one load: the same trajectories to the solver's
// tolerance, every solve converged; a load with statistics is not copied and stays on one worker.
TEST(SimulatorFemLoad, RunsSideBySideFlyAsTheyDoOneAfterAnother) {
  std::vector<SimulationConfig> configs;
  const LoadModel load =
      fem_gripper_load(box_gripper(2e5, 250.0, 1e-9), Eigen::Isometry3d::Identity());
  ASSERT_TRUE(load.copy);
  ASSERT_FALSE(load.shareable);
  for (const Eigen::Vector3d& target : {Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0, 0.5, 0),
                                        Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(-0.5, 0, 0)}) {
    SimulationConfig cfg;
    cfg.reference = setpoint_reference(target);
    cfg.duration = 0.5;
    cfg.rotors.enforce_limits = false;
    cfg.load = load;
    configs.push_back(cfg);
  }
  int calls = 0;
  omp_set_num_threads(1);
  const std::vector<SimulationResult> serial = simulate_all(configs, [&] { ++calls; });
  omp_set_num_threads(2);
  const std::vector<SimulationResult> parallel = simulate_all(configs, [&] { ++calls; });
  EXPECT_EQ(calls, 8);
  ASSERT_EQ(serial.size(), 4u);
  ASSERT_EQ(parallel.size(), 4u);
  for (std::size_t k = 0; k < serial.size(); ++k) {
    ASSERT_EQ(parallel[k].status, SimulationStatus::ok);
    EXPECT_EQ(parallel[k].load_failed_solves, 0);
    EXPECT_EQ(parallel[k].load_solves, serial[k].load_solves);
    ASSERT_EQ(parallel[k].position.rows(), serial[k].position.rows());
    EXPECT_LT((parallel[k].position - serial[k].position).cwiseAbs().maxCoeff(), 1e-9) << k;
    EXPECT_GT((serial[k].position.bottomRows(1) - serial[k].position.topRows(1)).norm(), 0.01);
  }
  auto stats = std::make_shared<FemLoadStats>();
  EXPECT_FALSE(
      fem_gripper_load(box_gripper(2e5, 250.0), Eigen::Isometry3d::Identity(), {}, stats).copy);
}

// The Fig. 4-1/4-2 gripper as shipped (geometry/sofa_gripper_scene.json): four Design 1 size
// fingers (0.18 x 0.025 x 0.025 m, thesis Sec. 4.1.1) hanging from the frame at +-0.1 m, copy k
// turned by 90k degrees, 1 x 1 x 6 cells, E = 2e4 Pa (docs/flight.md); 4.5e-4 m^3 in all.
FemScene design1_box_gripper(double density) {
  FemScene scene = load_fem_scene(std::filesystem::path(SOFTDRONE_SOURCE_DIR) /
                                  "geometry/sofa_gripper_scene.json");
  scene.material.density = density;
  return scene;
}

TEST(SimulatorFemLoad, HeavyShippedGripperHangsWithoutTorque) {
  // At rho = 1e5 the fingers stretch about tenfold (to ~2 m); an unturned Kuhn-subdivided box
  // then leans to one side, and four alike put a net pin torque on the drone (a 1.5 cm steady
  // position error in the Fig. 4-2 study). The shipped copies are turned by 90k degrees, so
  // the leans cancel: force and torque vanish at hover to the solver's tolerance.
  const FemScene scene = design1_box_gripper(1e5);
  const LoadModel load = fem_gripper_load(scene, Eigen::Isometry3d::Identity());
  const double weight = load.mass * 9.81;
  EXPECT_NEAR(load.mass, 45.0, 1e-9);
  const LoadWrench w = load.wrench(LoadInput{});
  ASSERT_TRUE(w.solve.converged);
  EXPECT_LT(w.force.norm(), 1e-6 * weight);
  EXPECT_LT(w.torque.head<2>().norm(), 1e-6 * weight * 0.1);
  // The unturned arrangement does lean: the check above can fail.
  FemScene unturned = scene;
  for (int k = 1; k < 4; ++k) {
    const Eigen::RowVector3d shift =
        scene.bodies[static_cast<std::size_t>(k)].mesh.nodes.colwise().mean() -
        scene.bodies[0].mesh.nodes.colwise().mean();
    unturned.bodies[static_cast<std::size_t>(k)].mesh.nodes =
        scene.bodies[0].mesh.nodes.rowwise() + shift;
  }
  const LoadWrench u =
      fem_gripper_load(unturned, Eigen::Isometry3d::Identity()).wrench(LoadInput{});
  ASSERT_TRUE(u.solve.converged);
  EXPECT_GT(u.torque.head<2>().norm(), 1e-3 * weight * 0.1);
}

SimulationResult fly_to_unit_target(double density, double force_scale, double duration) {
  SimulationConfig cfg;
  cfg.reference = setpoint_reference(Eigen::Vector3d(1.0, 0.0, 0.0));
  cfg.duration = duration;
  cfg.body.drag = 0.3;
  cfg.rotors.enforce_limits = false;
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.translation() = Eigen::Vector3d(0.0, 0.0, -0.02);
  cfg.load = fem_gripper_load(design1_box_gripper(density), mount, {}, nullptr, force_scale);
  return simulate(cfg);
}

TEST(SimulatorFemLoad, HeavierFemGripperConvergesMoreSlowly) {
  // Fig. 4-2 with the FEM gripper re-solved at every control step (100 Hz, 4 s): all three
  // densities converge; the heaviest (45 kg, rest inertia 0.9 kg m^2 about x against the
  // base's 0.08) has the longest tail. Measured 95% decay: 1.12, 1.10, 2.22 s.
  const double weight = 1.0 * 9.81;  // the base's weight: the coupling's force scale
  const SimulationResult light = fly_to_unit_target(1e-2, weight, 4.0);
  const SimulationResult medium = fly_to_unit_target(1e3, weight, 4.0);
  const SimulationResult heavy = fly_to_unit_target(1e5, weight, 4.0);
  for (const SimulationResult* r : {&light, &medium, &heavy}) {
    ASSERT_EQ(r->status, SimulationStatus::ok);
    EXPECT_EQ(r->load_solves, 400);
    EXPECT_EQ(r->load_failed_solves, 0);
    EXPECT_LT(r->decay_95_time, 3.0);
  }
  EXPECT_NEAR(light.decay_95_time, medium.decay_95_time, 0.1);
  EXPECT_GT(heavy.decay_95_time, medium.decay_95_time + 0.5);
  EXPECT_GT(heavy.max_position_error, 1.0 - 1e-9);
}

TEST(SimulatorFemLoad, ToleranceOfAVeryLightGripperFollowsTheForceScale) {
  // rho = 1e-2: the gripper's own loads (~1e-5 N) are below what the pin springs' round-off
  // lets Newton resolve at a relative 1e-7, so without a force scale the solves stall at the
  // iteration limit (and are reported); measured against the base's weight they converge.
  const SimulationResult bare = fly_to_unit_target(1e-2, 0.0, 0.05);
  EXPECT_GT(bare.load_failed_solves, 0);
  EXPECT_EQ(bare.load_failed_solves,
            static_cast<int>(bare.load_converged.size()) -
                std::count(bare.load_converged.begin(), bare.load_converged.end(), 1));
  const SimulationResult scaled = fly_to_unit_target(1e-2, 9.81, 0.05);
  EXPECT_EQ(scaled.load_failed_solves, 0);
  EXPECT_EQ(scaled.load_solves, 5);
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
