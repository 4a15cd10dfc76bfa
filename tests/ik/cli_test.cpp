// softdrone plan-grasp / ik exit codes: bad plans and options exit 2 and write nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  const std::string command = std::string(SOFTDRONE_CLI) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path plan_file(const std::string& name, const std::string& target) {
  const fs::path dir =
      fs::temp_directory_path() / ("softdrone_ik_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / name) << R"({"design": ")" SOFTDRONE_SOURCE_DIR R"(/geometry/design2.json",
    "target_m": )" << target << R"(, "grasp_time_s": 2.0,
    "trajectory": {"straight_line": {"start_m": [-2, 0, 0.15], "end_m": [0, 0, 0.15]}}})";
  return dir / name;
}

TEST(IkCli, BadPlansExitTwoAndWriteNothing) {
  const fs::path out =
      fs::temp_directory_path() / ("softdrone_ik_cli_out_" + std::to_string(::getpid()));
  // Unreachable target.
  EXPECT_EQ(
      run("plan-grasp " + plan_file("far.json", "[0, 0, -2]").string() + " --out " + out.string()),
      2);
  // t_a outside [0, t_g]: the target is behind the start.
  EXPECT_EQ(run("plan-grasp " + plan_file("behind.json", "[-2.2, 0, 0]").string() + " --out " +
                out.string()),
            2);
  EXPECT_FALSE(fs::exists(out));
  // A good plan on the kinematic stand-in writes the schedule and the byte stream.
  EXPECT_EQ(run("plan-grasp " + plan_file("ok.json", "[0, 0, 0]").string() + " --out " +
                out.string() + " --json"),
            0);
  EXPECT_TRUE(fs::exists(out / "setpoints.bin"));
  EXPECT_TRUE(fs::exists(out / "schedule.csv"));
  EXPECT_EQ(fs::file_size(out / "setpoints.bin") % 6, 0u);
  // Bad options.
  EXPECT_EQ(run("ik " SOFTDRONE_SOURCE_DIR
                "/geometry/design2_scene.json --objective open --target 0,0,0"),
            2);
  EXPECT_EQ(
      run("ik " SOFTDRONE_SOURCE_DIR "/geometry/design2_scene.json --objective grasp --target 0,0"),
      2);
}

}  // namespace
