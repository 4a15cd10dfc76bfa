// softdrone plan-grasp / ik exit codes: bad plans and options exit 2 naming the field and the
// allowed values, and write nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {

namespace fs = std::filesystem;
using test::run_cli;

const std::string kScene = SOFTDRONE_SOURCE_DIR "/geometry/design2_scene.json";

// A straight-line plan towards TARGET with EXTRA keys merged in.
fs::path plan_file(const fs::path& dir, const std::string& name, const nlohmann::json& target,
                   const nlohmann::json& extra = nlohmann::json::object()) {
  nlohmann::json plan = {
      {"design", SOFTDRONE_SOURCE_DIR "/geometry/design2.json"},
      {"target_m", target},
      {"grasp_time_s", 2.0},
      {"trajectory", {{"straight_line", {{"start_m", {-2, 0, 0.15}}, {"end_m", {0, 0, 0.15}}}}}}};
  plan.update(extra);
  std::ofstream(dir / name) << plan.dump(2);
  return dir / name;
}

// Expects `softdrone ARGS` to exit 2 with every one of WORDS in its message and no stdout.
void expect_bad_input(const std::string& args, const std::vector<std::string>& words) {
  const auto r = run_cli(args + " --json");
  EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
  EXPECT_NE(r.err.find("bad input"), std::string::npos) << args << ": " << r.err;
  for (const auto& w : words) EXPECT_NE(r.err.find(w), std::string::npos) << args << ": " << r.err;
  EXPECT_TRUE(r.out.empty()) << args << ": " << r.out;
}

TEST(IkCli, BadPlansExitTwoAndWriteNothing) {
  const test::TempDir dir("softdrone_ik_cli");
  const fs::path out = dir / "out";
  // Unreachable target.
  EXPECT_EQ(run_cli("plan-grasp " + plan_file(dir, "far.json", {0, 0, -2}).string() + " --out " +
                    out.string())
                .exit_code,
            2);
  // t_a outside [0, t_g]: the target is behind the start.
  EXPECT_EQ(run_cli("plan-grasp " + plan_file(dir, "behind.json", {-2.2, 0, 0}).string() +
                    " --out " + out.string())
                .exit_code,
            2);
  EXPECT_FALSE(fs::exists(out));
  // A good plan on the kinematic stand-in writes the schedule and the byte stream.
  EXPECT_EQ(run_cli("plan-grasp " + plan_file(dir, "ok.json", {0, 0, 0}).string() + " --out " +
                    out.string() + " --json")
                .exit_code,
            0);
  EXPECT_TRUE(fs::exists(out / "setpoints.bin"));
  EXPECT_TRUE(fs::exists(out / "schedule.csv"));
  EXPECT_EQ(fs::file_size(out / "setpoints.bin") % 6, 0u);
}

TEST(IkCli, BadPlanFieldsAreNamedWithTheirAllowedValues) {
  const test::TempDir dir("softdrone_ik_cli");
  const fs::path out = dir / "out";
  const auto plan = [&](const std::string& name, const nlohmann::json& extra) {
    const fs::path file = plan_file(dir, name, {0, 0, 0}, extra);
    return "plan-grasp " + file.string() + " --out " + out.string();
  };
  expect_bad_input(plan("method.json", {{"method", "newton"}}), {"method.json", "method", "ipopt"});
  expect_bad_input(plan("strategy.json", {{"strategy", "exact"}}),
                   {"strategy.json", "strategy", "trust-region"});
  expect_bad_input(plan("objective.json", {{"approach_objective", "grasp"}}),
                   {"objective.json", "approach_objective", "approach-c1"});
  // The schedule's times and rates.
  expect_bad_input(plan("final.json", {{"final_time_s", 1.0}}),
                   {"final.json", "final_time_s", "[2"});
  expect_bad_input(plan("rate.json", {{"schedule_rate_hz", 0}}),
                   {"rate.json", "schedule_rate_hz", "[0.1, 100000]"});
  expect_bad_input(plan("stream.json", {{"stream_rate_hz", -1}}),
                   {"stream.json", "stream_rate_hz", "[0.1, 10000]"});
  // A two-finger design has no four coupled rest lengths.
  nlohmann::json design;
  std::ifstream(SOFTDRONE_SOURCE_DIR "/geometry/design2.json") >> design;
  design["placement"]["finger_count"] = 2;
  std::ofstream(dir / "two.json") << design.dump();
  expect_bad_input(plan("two_fingers.json", {{"design", (dir / "two.json").string()}}),
                   {"two.json", "placement.finger_count", "allowed: 4"});
  EXPECT_FALSE(fs::exists(out));
}

TEST(IkCli, BadIkOptionsAreNamedWithTheirAllowedValues) {
  const std::string ik = "ik " + kScene + " --target 0,0,0";
  expect_bad_input(ik + " --objective open", {"--objective", "allowed: grasp, approach-c1"});
  expect_bad_input(ik + " --objective grasp --method newton", {"--method", "allowed: ipopt"});
  expect_bad_input(ik + " --objective grasp --strategy exact",
                   {"--strategy", "allowed: trust-region, direct"});
  expect_bad_input("ik " + kScene + " --objective grasp --target 0,0", {"--target", "X,Y,Z"});
  expect_bad_input(ik + " --objective grasp --max-iterations 0", {"--max-iterations", ">= 1"});
}

}  // namespace
}  // namespace softdrone
