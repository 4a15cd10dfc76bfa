// softdrone grasp end to end on a small two-finger gripper: the summary's keys and outcome, the
// files (HDF5 history, ParaView series, GIF), and bad trial files naming the file and field.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "softdrone/io/hdf5_file.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {

void write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

// Two box fingers under the drone (4 cm apart), a hover at HEIGHT, an object on the ground.
void write_trial(const std::filesystem::path& dir, double height, const std::string& object) {
  write(dir / "scene.json", R"({
    "mesh": {"box": [0.02, 0.02, 0.1], "cells": [1, 1, 3],
             "copies": [{"center": [0.03, 0, -0.05]}, {"center": [-0.03, 0, -0.05], "yaw_deg": 180}]},
    "material": {"youngs_modulus": 1e5, "poisson_ratio": 0.3, "density": 500},
    "pins": {"box": [[-1, -1, -1e-9], [1, 1, 1]]},
    "pin_stiffness": 1e5,
    "solver": {"tolerance": 1e-8}})");
  write(dir / "flight.json", R"({"duration": 0.1, "time_step": 0.001, "control_rate_hz": 100,
    "body": {"mass": 1.0}, "reference": {"type": "setpoint", "position": [0, 0, )" +
                                 std::to_string(height) + R"(]},
    "initial": {"position": [0, 0, )" +
                                 std::to_string(height) + R"(]}})");
  write(dir / "trial.json",
        R"({"simulation": "flight.json", "gripper": {"scene": "scene.json"},
    "object": )" +
            object + R"(, "dynamics": {"time_step": 0.01}, "output": {"history_rate_hz": 50}})");
}

TEST(GraspCli, AHoverFarAboveTheObjectIsAMissWithEveryFileWritten) {
  const test::TempDir dir("softdrone_grasp_cli");
  write_trial(
      dir.path(), 0.6,
      R"({"shape": "box", "dimensions": [0.03, 0.03, 0.03], "mass": 0.1, "position": [0, 0, 0.031]})");
  const test::CliResult r = test::run_cli("grasp '" + (dir / "trial.json").string() + "' --out '" +
                                          (dir / "out").string() + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["outcome"], "miss");
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["reason"], "the fingers never touched the object");
  EXPECT_EQ(j["max_penetration_m"], 0.0);
  EXPECT_GT(j["min_gap_m"].get<double>(), 0.0);
  EXPECT_NEAR(j["simulated_s"].get<double>(), 0.1, 1e-9);
  EXPECT_EQ(j["steps"], 10);
  for (const char* key : {"object_lift_m", "max_contact_force_N", "time_s", "drone_stable"})
    EXPECT_TRUE(j.contains(key)) << key;
  const Hdf5File h5(dir / "out/history.h5", Hdf5File::Mode::read);
  EXPECT_EQ(h5.read_matrix("frames/time").size(), 6);  // 0, 0.02, ..., 0.1
  EXPECT_EQ(h5.read_matrix("frames/finger_nodes").cols(), 2 * 16 * 3);
  EXPECT_TRUE(h5.exists("flight/position"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out/fingers.pvd"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out/object/object_00005.vtu"));
  std::ifstream gif(dir / "out/side_view.gif", std::ios::binary);
  char magic[4] = {};
  gif.read(magic, 3);
  EXPECT_EQ(std::string(magic), "GIF");
}

TEST(GraspCli, BadTrialFilesExitTwoNamingTheFileAndField) {
  const test::TempDir dir("softdrone_grasp_cli_bad");
  write_trial(
      dir.path(), 0.6,
      R"({"shape": "sphere", "dimensions": [0.03], "mass": 0.1, "position": [0, 0, -0.1]})");
  test::CliResult r = test::run_cli("grasp '" + (dir / "trial.json").string() + "' --out '" +
                                    (dir / "o").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("object.position"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("trial.json"), std::string::npos) << r.err;
  write_trial(dir.path(), 0.6,
              R"({"shape": "cone", "dimensions": [0.03], "mass": 0.1, "position": [0, 0, 0.1]})");
  r = test::run_cli("grasp '" + (dir / "trial.json").string() + "' --out '" + (dir / "o").string() +
                    "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("object.shape"), std::string::npos) << r.err;
  write_trial(
      dir.path(), 0.08,
      R"({"shape": "sphere", "dimensions": [0.03], "mass": 0.1, "position": [0.5, 0, 0.031]})");
  r = test::run_cli("grasp '" + (dir / "trial.json").string() + "' --out '" + (dir / "o").string() +
                    "'");
  EXPECT_EQ(r.exit_code, 2);  // 10 cm fingers hanging from 8 cm
  EXPECT_NE(r.err.find("into the ground"), std::string::npos) << r.err;
  // A plan's schedule of four rest lengths for a gripper without tendons, and a missing one.
  {
    Hdf5File h5(dir / "schedule.h5", Hdf5File::Mode::create);
    h5.write("schedule/t", std::vector<double>{0.0, 1.0});
    h5.write("schedule/rest_lengths", Eigen::MatrixXd(Eigen::MatrixXd::Constant(2, 4, 0.2)));
  }
  // The trial with KEYS added to its gripper section.
  auto run_with_gripper_keys = [&](const std::string& keys) {
    write_trial(
        dir.path(), 0.6,
        R"({"shape": "sphere", "dimensions": [0.03], "mass": 0.1, "position": [0.5, 0, 0.031]})");
    std::stringstream buffer;
    buffer << std::ifstream(dir / "trial.json").rdbuf();
    std::string text = buffer.str();
    text.replace(text.find(R"("scene": "scene.json")"), 21, R"("scene": "scene.json", )" + keys);
    write(dir / "trial.json", text);
    return test::run_cli("grasp '" + (dir / "trial.json").string() + "' --out '" +
                         (dir / "o").string() + "'");
  };
  for (const std::string plan : {"schedule.h5", "missing.h5"}) {
    r = run_with_gripper_keys(R"("plan_schedule": ")" + plan + "\"");
    EXPECT_EQ(r.exit_code, 2) << plan;
    EXPECT_NE(r.err.find("gripper.plan_schedule"), std::string::npos) << r.err;
  }
  // A winch speed limit with no schedule to limit.
  r = run_with_gripper_keys(R"("winch_speed_m_s": 0.2)");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("gripper.winch_speed_m_s"), std::string::npos) << r.err;
  write_trial(dir.path(), 0.6,
              R"({"shape": "box", "dimensions": [0.03], "density": 100, "position": [0, 0, 0.1]})");
  r = test::run_cli("grasp '" + (dir / "trial.json").string() + "' --out '" + (dir / "o").string() +
                    "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("object.dimensions"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace softdrone
