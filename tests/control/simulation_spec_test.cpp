#include "softdrone/control/simulation_spec.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "softdrone/io/input_error.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {

// This process's folder (ctest runs each test in its own process).
const std::filesystem::path& scratch() {
  static const test::TempDir dir("softdrone_simulation");
  return dir;
}

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  std::ofstream(scratch() / name) << text;
  return scratch() / name;
}

TEST(SimulationSpec, ShippedStudiesLoad) {
  const std::filesystem::path studies = std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "studies";
  for (const char* name :
       {"sim_fig4_1_unit_circle.json", "sim_fig4_2_density_1e5.json", "sim_lee2010_case1.json",
        "sim_lee2010_case2.json", "sim_grasp_trajectory.json"}) {
    const SimulationSpec spec = load_simulation_spec(studies / name);
    EXPECT_FALSE(simulation_runs(spec).empty()) << name;
  }
  const SimulationSpec circle = load_simulation_spec(studies / "sim_fig4_1_unit_circle.json");
  ASSERT_EQ(circle.targets.size(), 20u);
  for (const auto& t : circle.targets) EXPECT_NEAR(t.head<2>().norm(), 1.0, 1e-12);
  // The FEM gripper's mass follows the load's density override (the scene says 250 kg/m^3).
  EXPECT_NEAR(load_simulation_spec(studies / "sim_fig4_2_density_1e5.json").config.load.mass, 45.0,
              1e-9);
  EXPECT_NEAR(circle.config.load.mass, 250 * 4.5e-4, 1e-12);
}

TEST(SimulationSpec, BadSpecsNameTheField) {
  auto error_of = [](const std::string& text) {
    try {
      load_simulation_spec(write_file("bad.json", text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of(R"({"reference": {"type": "circle"}})").find("reference.type"),
            std::string::npos);
  EXPECT_NE(
      error_of(R"({"reference": {"type": "setpoint"}, "body": {"mass": -1}})").find("body.mass"),
      std::string::npos);
  EXPECT_NE(
      error_of(
          R"({"reference": {"type": "setpoint"}, "initial": {"rotation": [1,0,0,0,1,0,0,0,2]}})")
          .find("initial.rotation"),
      std::string::npos);
  EXPECT_NE(error_of(R"({"reference": {"type": "setpoint"}, "speed": 3})").find("speed"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"duration": 1})").find("reference"), std::string::npos);
  const std::string scene =
      (std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry/sofa_gripper_scene.json").string();
  EXPECT_NE(error_of(R"({"reference": {"type": "setpoint"}, "load": {"type": "fem", "scene": ")" +
                     scene + R"(", "density": -1}})")
                .find("load.density"),
            std::string::npos);
}

TEST(SimulationSpec, CliRunsAndRejectsBadInputWithExitTwo) {
  const std::filesystem::path& dir = scratch();
  const auto good = write_file(
      "hover.json",
      R"({"duration": 1.0, "reference": {"type": "setpoint", "position": [0.2, 0, 0]}})");
  const auto out = dir / "out";
  EXPECT_EQ(
      test::run_cli("simulate " + good.string() + " --out " + out.string() + " --no-plots --json")
          .exit_code,
      0);
  EXPECT_TRUE(std::filesystem::exists(out / "history.h5"));
  EXPECT_TRUE(std::filesystem::exists(out / "drone.pvd"));
  const auto bad =
      write_file("bad_rate.json", R"({"control_rate_hz": -5, "reference": {"type": "setpoint"}})");
  EXPECT_EQ(
      test::run_cli("simulate " + bad.string() + " --out " + (dir / "never").string()).exit_code,
      2);
  EXPECT_FALSE(std::filesystem::exists(dir / "never"));
}

TEST(SimulationSpec, CliReportsFemLoadSolvesAndFailsOnNonConvergedOnes) {
  const std::filesystem::path& dir = scratch();
  const std::string scene_head =
      R"({"mesh": {"box": [0.12, 0.02, 0.02], "cells": [4, 1, 1]},
          "material": {"youngs_modulus": 2e5, "poisson_ratio": 0.25, "density": 250},
          "pins": "mount", "pin_stiffness": 1e5, )";
  write_file("fem_ok.json", scene_head + R"("solver": {"tolerance": 1e-8}})");
  write_file("fem_stuck.json",
             scene_head + R"("solver": {"max_iterations": 0, "continuation": false}})");
  auto run = [&](const std::string& scene, nlohmann::json& out) {
    const auto sim = write_file("fem_sim.json", R"({"duration": 0.2, "body": {"drag": 0.3},
          "reference": {"type": "setpoint", "position": [0.2, 0, 0]},
          "load": {"type": "fem", "force_scale_N": 0, "scene": ")" +
                                                    scene + R"("}})");
    const test::CliResult r = test::run_cli("simulate " + sim.string() + " --out " +
                                            (dir / "fem_out").string() + " --no-plots --json");
    out = nlohmann::json::parse(r.out);
    return r.exit_code;
  };
  nlohmann::json j;
  EXPECT_EQ(run("fem_ok.json", j), 0);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["load_solves"], 20);
  EXPECT_EQ(j["load_failed_solves"], 0);
  EXPECT_LE(j["load_worst_residual"].get<double>(), 1e-8);
  EXPECT_GT(j["load_newton_iterations_per_step"].get<double>(), 0.0);
  // No Newton iterations allowed (and no continuation): every solve fails, the run says so and
  // exits 1.
  EXPECT_EQ(run("fem_stuck.json", j), 1);
  EXPECT_EQ(j["status"], "load_not_converged");
  EXPECT_EQ(j["load_failed_solves"], 20);
  EXPECT_GT(j["load_worst_residual"].get<double>(), 1e-3);
}

}  // namespace
}  // namespace softdrone
