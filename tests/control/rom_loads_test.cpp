// The FEM gripper's loop loads on a reduced model (rom/gripper_equilibrium.hpp): the Theorem-2
// torque curve and the flight's load wrench agree with the full FEM's within the model's
// accuracy, every certified answer is admissible and counted in the report, which names the
// model; the full model reports none. "auto" (rom/rom_choice.hpp) trains once into the user's
// cache folder under the finger's fingerprint and reads that file afterwards.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "softdrone/control/load_torque_fem.hpp"
#include "softdrone/control/simulator_fem_load.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/rom/finger_frame.hpp"
#include "softdrone/rom/reduced_model_file.hpp"
#include "softdrone/rom/rom_choice.hpp"
#include "softdrone/rom/rom_training.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "support/cli.hpp"
#include "support/coarse_facing_fingers.hpp"
#include "support/design_scene.hpp"

namespace softdrone {
namespace {

FemScene coarse_gripper(const test::TempDir& dir) {
  return test::coarse_facing_fingers(dir, "0.20, 0.20, 0.205, 0.205");
}

// A model trained over the rest lengths around the scene's and the effective gravity of tilts
// up to 70 degrees (|g - g_tilted| = 2 g sin(35 deg) = 11.3 m/s^2), written into DIR.
std::filesystem::path trained_rom(const FemScene& scene, const test::TempDir& dir) {
  RomTrainingOptions o;
  o.samples = 12;
  o.validation = 1;
  o.rest_length_min = Eigen::Vector2d(0.19, 0.19);
  o.rest_length_max = Eigen::Vector2d(0.215, 0.215);
  o.max_acceleration = 12.0;
  const auto file = dir / "gripper.rom.h5";
  write_reduced_model(file, train_reduced_model(scene, o));
  return file;
}

TEST(RomLoads, TorqueCurveOnTheReducedModelMatchesTheFullFemAndIsCertified) {
  const test::TempDir dir("softdrone_rom_loads");
  FemScene scene = coarse_gripper(dir);
  FemLoadOptions o;
  o.angles = 7;
  o.theta_max = 1.2;
  const FemTorqueCurve full = fem_load_torque_curve(scene, o);
  ASSERT_TRUE(full.converged) << full.worst_status;
  EXPECT_TRUE(full.rom.is_null());
  scene.rom = trained_rom(scene, dir);
  const FemTorqueCurve reduced = fem_load_torque_curve(scene, o);
  ASSERT_TRUE(reduced.converged) << reduced.worst_status;
  ASSERT_FALSE(reduced.rom.is_null());
  EXPECT_EQ(reduced.rom["file"], scene.rom.string());
  EXPECT_EQ(reduced.rom["certified_answers"].get<int>(), o.angles);
  EXPECT_GT(reduced.rom["certificate_min_volume_ratio"].get<double>(), 0.0);
  EXPECT_GT(reduced.rom["certificate_residual"].get<double>(), 0.0);
  EXPECT_FALSE(reduced.rom["extrapolated"].get<bool>());
  // The torque less its rigid part (what the deformation adds) on both models: the reduced
  // curve's is within 10 % of the full one's at every angle, the curves within 0.5 %.
  double range = 0.0;
  for (double t : full.torque) range = std::max(range, std::abs(t));
  ASSERT_GT(range, 0.0);
  EXPECT_NEAR(reduced.first_moment, full.first_moment, 1e-3 * full.first_moment);
  EXPECT_NEAR(reduced.gripper_mass, full.gripper_mass, 1e-12);
  for (std::size_t k = 0; k < full.theta.size(); ++k) {
    EXPECT_NEAR(reduced.torque[k], full.torque[k], 5e-3 * range) << "theta " << full.theta[k];
    const double rigid = -full.first_moment * 9.81 * std::sin(full.theta[k]);
    const double soft_full = full.torque[k] - rigid, soft_reduced = reduced.torque[k] - rigid;
    EXPECT_NEAR(soft_reduced, soft_full, 0.1 * std::abs(soft_full) + 1e-6 * range)
        << "theta " << full.theta[k];
  }
  // On the full model the pin reactions and the weight's moment agree (the reduced curve's
  // torque is the latter).
  EXPECT_LT(full.max_torque_balance_error, 1e-6);
}

TEST(RomLoads, FlightLoadOnTheReducedModelGivesTheFullWrenchAndCertifiesFirstAndLast) {
  const test::TempDir dir("softdrone_rom_loads");
  FemScene scene = coarse_gripper(dir);
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.translation() = Eigen::Vector3d(0.0, 0.0, -0.03);
  const LoadModel full = fem_gripper_load(scene, mount);
  EXPECT_FALSE(full.report);
  scene.rom = trained_rom(scene, dir);
  const LoadModel reduced = fem_gripper_load(scene, mount);
  ASSERT_TRUE(reduced.report);
  EXPECT_NEAR(reduced.mass, full.mass, 1e-12);
  // Three control steps: level, then pitched by 0.4 rad and accelerating sideways.
  LoadInput in;
  in.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  double largest = 0.0;
  for (int step = 0; step < 3; ++step) {
    in.t = 0.01 * step;
    in.state.rotation =
        Eigen::AngleAxisd(step == 0 ? 0.0 : 0.4, Eigen::Vector3d::UnitY()).toRotationMatrix();
    in.acceleration = Eigen::Vector3d(step == 2 ? 2.0 : 0.0, 0.0, 0.0);
    const LoadWrench a = full.wrench(in), b = reduced.wrench(in);
    ASSERT_TRUE(a.solve.converged);
    ASSERT_TRUE(b.solve.converged);
    largest = std::max(largest, a.torque.norm());
    EXPECT_LT((b.torque - a.torque).norm(), 0.02 * a.torque.norm() + 1e-9) << "step " << step;
    EXPECT_LT((b.force - a.force).norm(), 1e-3 * full.mass * 9.81) << "step " << step;
  }
  EXPECT_GT(largest, 0.0);
  const nlohmann::json report = reduced.report();
  ASSERT_TRUE(report.contains("rom"));
  EXPECT_EQ(report["rom"]["certified_answers"].get<int>(), 2);  // the first and the last
  EXPECT_GT(report["rom"]["certificate_min_volume_ratio"].get<double>(), 0.0);
  EXPECT_EQ(reduced.report()["rom"]["certified_answers"].get<int>(), 2);  // not twice
}

// simulate and stability take --rom (and refuse it with --full); their JSON carries the model's
// report, the stability one the FEM torque curve it analysed.
TEST(RomLoads, SimulateAndStabilityCommandsRunOnTheReducedModel) {
  const test::TempDir dir("softdrone_rom_loads_cli");
  const FemScene scene = coarse_gripper(dir);
  const std::filesystem::path rom = trained_rom(scene, dir);
  const std::string scene_file = (dir / "design2_scene.json").string();
  const auto sim = dir / "flight.json";
  std::ofstream(sim) << R"({"duration": 0.05, "time_step": 0.005, "control_rate_hz": 100,
    "body": {"mass": 1.7, "inertia": [0.08, 0.08, 0.14]},
    "rotors": {"enforce_limits": false}, "controller": {"type": "geometric"},
    "reference": {"type": "setpoint", "position": [0.1, 0, 0]},
    "load": {"type": "fem", "scene": ")"
                     << scene_file << R"(", "mount_offset": [0, 0, -0.03]}})";
  const test::CliResult flown =
      test::run_cli("simulate '" + sim.string() + "' --out '" + (dir / "flight").string() +
                    "' --rom '" + rom.string() + "' --no-plots --json");
  ASSERT_EQ(flown.exit_code, 0) << flown.err;
  const nlohmann::json f = nlohmann::json::parse(flown.out);
  EXPECT_EQ(f["load_solves"].get<int>(), 5);
  EXPECT_EQ(f["rom"]["file"], rom.string());
  EXPECT_EQ(f["rom"]["certified_answers"].get<int>(), 2);
  EXPECT_GT(f["rom"]["certificate_min_volume_ratio"].get<double>(), 0.0);
  const test::CliResult both =
      test::run_cli("simulate '" + sim.string() + "' --out '" + (dir / "x").string() + "' --rom '" +
                    rom.string() + "' --full --json");
  EXPECT_EQ(both.exit_code, 2) << both.err;
  EXPECT_NE(both.err.find("--full"), std::string::npos) << both.err;

  const test::CliResult stable =
      test::run_cli("stability --load 'fem:" + scene_file + "' --rom '" + rom.string() +
                    "' --mass 1.9 --inertia 0.08 --duration 1 --json");
  ASSERT_TRUE(stable.exit_code == 0 || stable.exit_code == 1) << stable.err;
  const nlohmann::json t = nlohmann::json::parse(stable.out);
  const nlohmann::json& report = t["load_report"];
  EXPECT_EQ(report["theta"].size(), 31u);
  EXPECT_EQ(report["torque"].size(), 31u);
  EXPECT_EQ(report["rom"]["certified_answers"].get<int>(), 31);
  // The curve reaches +-90 degrees, past the training box's 70.
  EXPECT_TRUE(report["rom"]["extrapolated"].get<bool>());
  EXPECT_NE(stable.err.find("extrapolated"), std::string::npos) << stable.err;
  EXPECT_NEAR(t["params"]["m_L"].get<double>(), report["first_moment"].get<double>(), 1e-12);
}

TEST(RomChoice, FullExcludesRomAndTheCommandComesBeforeTheScene) {
  FemScene scene;
  scene.rom = "scene.rom.h5";
  EXPECT_EQ(chosen_rom("", false, scene), "scene.rom.h5");
  EXPECT_EQ(chosen_rom("given.h5", false, scene), "given.h5");
  EXPECT_EQ(chosen_rom("", true, scene), "");
  EXPECT_THROW(chosen_rom("given.h5", true, scene), InputError);
  EXPECT_EQ(chosen_rom(ModelChoice{kAutoRom, false}, scene), kAutoRom);
}

TEST(RomChoice, AutoTrainsOnceIntoTheCacheFolderAndReusesIt) {
  const test::TempDir dir("softdrone_rom_auto");
  const std::string scene =
      test::write_design2_scene(
          dir, R"("fingers": [0], "edge_length_m": 0.02, "facet_distance_m": 0.003)", 1,
          "0.20, 0.20, 0.205, 0.205")
          .string();
  const std::string env = "XDG_CACHE_HOME='" + (dir / "cache").string() + "'";
  const test::CliResult first = test::run_cli(
      "solve '" + scene + "' --out '" + (dir / "a.h5").string() + "' --rom auto --json", env);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const FemScene loaded = load_fem_scene(scene);
  const std::filesystem::path cached =
      dir / "cache" / "softdrone" / "rom" / (scene_body_fingerprint(loaded, 0) + ".h5");
  ASSERT_TRUE(std::filesystem::exists(cached)) << first.err;
  EXPECT_NE(first.err.find("training one"), std::string::npos) << first.err;
  const nlohmann::json a = nlohmann::json::parse(first.out);
  EXPECT_EQ(a["rom"]["file"], cached.string());
  EXPECT_EQ(read_reduced_model(cached).fingerprint, scene_body_fingerprint(loaded, 0));
  const auto written = std::filesystem::last_write_time(cached);
  // Again, from the scene's own key: the cached model, not a new training.
  {
    std::ifstream in(scene);
    nlohmann::json j = nlohmann::json::parse(in);
    j["rom"] = "auto";
    std::ofstream(dir / "with_rom.json") << j.dump();
  }
  const test::CliResult second =
      test::run_cli("solve '" + (dir / "with_rom.json").string() + "' --out '" +
                        (dir / "b.h5").string() + "' --json",
                    env);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(second.err.find("training one"), std::string::npos) << second.err;
  EXPECT_NE(second.err.find("the cached model"), std::string::npos) << second.err;
  EXPECT_EQ(std::filesystem::last_write_time(cached), written);
  const nlohmann::json b = nlohmann::json::parse(second.out);
  EXPECT_EQ(b["fingertips"], a["fingertips"]);
  // --full keeps the full FEM whatever the scene says.
  const test::CliResult full =
      test::run_cli("solve '" + (dir / "with_rom.json").string() + "' --out '" +
                        (dir / "c.h5").string() + "' --full --json",
                    env);
  ASSERT_EQ(full.exit_code, 0) << full.err;
  EXPECT_EQ(nlohmann::json::parse(full.out)["model"], "fem");
}

}  // namespace
}  // namespace softdrone
