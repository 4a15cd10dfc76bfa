// softdrone solve: JSON contract, HDF5 layout, exit codes (0 converged, 1 not, 2 bad input).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "softdrone/io/hdf5_file.hpp"
#include "support/cli.hpp"
#include "support/design_scene.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {

const std::filesystem::path kData = std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "tests/data/fem";

TEST(SolveCli, WritesTheResultLayoutAndPrintsOneJsonObject) {
  const test::TempDir dir("softdrone_solve_cli");
  const auto h5 = dir / "beam.h5", vtu = dir / "beam.vtu";
  const test::CliResult r =
      test::run_cli("solve " + (kData / "beam_tendon.json").string() + " --out " + h5.string() +
                    " --vtu " + vtu.string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "converged");
  EXPECT_LE(j["residual"].get<double>(), 1e-9);
  EXPECT_GT(j["iterations"].get<int>(), 0);
  EXPECT_GE(j["solve_s"].get<double>(), 0.0);
  ASSERT_EQ(j["fingertips"].size(), 1u);
  EXPECT_EQ(j["fingertips"][0].size(), 3u);
  EXPECT_TRUE(std::filesystem::exists(vtu));
  Hdf5File file(h5, Hdf5File::Mode::read);
  EXPECT_EQ(file.read_matrix("mesh/nodes").rows(), 44);
  EXPECT_EQ(file.read_matrix("solution/positions").cols(), 3);
  EXPECT_EQ(file.read_int_matrix("mesh/tets").cols(), 4);
  EXPECT_TRUE(file.exists("mesh/pins"));
  EXPECT_TRUE(file.exists("mesh/fingertips"));
  EXPECT_TRUE(file.exists("tendons/0/nodes"));
  EXPECT_TRUE(file.exists("solution/tendon_tension"));
  EXPECT_EQ(file.read_string_attribute("/", "status"), "converged");
  EXPECT_GT(file.read_int_attribute("/", "iterations"), 0);
  EXPECT_LE(file.read_double_attribute("/", "residual"), 1e-9);
}

TEST(SolveCli, NotConvergedIsExitOneWithStatusAndBadInputIsExitTwo) {
  const test::TempDir dir("softdrone_solve_cli");
  std::ifstream in(kData / "beam_tendon.json");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const std::string from = "\"max_iterations\": 100";
  text.replace(text.find(from), from.size(), "\"max_iterations\": 1");
  // One direct iteration is not enough; the continuation gets there and says so.
  const auto continued = dir / "continued.json";
  std::ofstream(continued) << text;
  const test::CliResult c = test::run_cli("solve " + continued.string() + " --out " +
                                          (dir / "c.h5").string() + " --json");
  EXPECT_EQ(c.exit_code, 0) << c.err;
  const nlohmann::json cj = nlohmann::json::parse(c.out);
  EXPECT_EQ(cj["status"], "converged");
  EXPECT_EQ(cj["continued"], true);
  EXPECT_GT(cj["continuation_steps"].get<int>(), 0);
  EXPECT_LE(cj["residual"].get<double>(), 1e-9);
  // Without continuation it ends unconverged: exit 1, with the status.
  const std::string solver = "\"solver\": {";
  text.replace(text.find(solver), solver.size(), solver + "\"continuation\": false, ");
  const auto scene = dir / "one_iteration.json";
  std::ofstream(scene) << text;
  const test::CliResult r =
      test::run_cli("solve " + scene.string() + " --out " + (dir / "one.h5").string() + " --json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "max_iterations");
  const auto bad = dir / "bad.json";
  std::ofstream(bad) << "{\"mesh\": \"nowhere.msh\", \"pins\": \"mount\"}";
  const auto none = dir / "none.h5";
  std::filesystem::remove(none);
  EXPECT_EQ(test::run_cli("solve " + bad.string() + " --out " + none.string()).exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(none));  // nothing written for rejected input
}

// A design scene reports each finger's equivalent joint angles: the thesis' grasp lengths close
// every joint of one Design 2 finger (linear tets) against the calibrated state, and a box scene
// has none.
TEST(SolveCli, DesignScenesReportJointAngles) {
  const test::TempDir dir("softdrone_solve_joints");
  auto angles = [&](const std::string& lengths) {
    const auto scene = test::write_design2_scene(dir, R"("fingers": [0])", 1, lengths);
    const test::CliResult r =
        test::run_cli("solve " + scene.string() + " --out " + (dir / "r.h5").string() + " --json");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["joint_angles_deg"].size(), 1u);
    return j["joint_angles_deg"][0].get<std::vector<double>>();
  };
  const std::vector<double> calibrated = angles("0.19, 0.19, 0.208, 0.208");
  const std::vector<double> grasp = angles("0.225, 0.225, 0.19, 0.19");
  ASSERT_EQ(calibrated.size(), 3u);
  ASSERT_EQ(grasp.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_GT(grasp[k], calibrated[k] + 1.0) << "joint " << k + 1;
  EXPECT_GT(grasp[0], 5.0);
  const test::CliResult box = test::run_cli("solve " + (kData / "beam_tendon.json").string() +
                                            " --out " + (dir / "b.h5").string() + " --json");
  EXPECT_FALSE(nlohmann::json::parse(box.out).contains("joint_angles_deg"));
}

}  // namespace
}  // namespace softdrone
