#include "softdrone/trajectory/trajectory_spec.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "softdrone/io/input_error.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {

std::filesystem::path write_spec(const std::string& name, const std::string& text) {
  static const test::TempDir dir("softdrone_trajectory");  // one per test process
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& text) {
  try {
    load_trajectory_spec(write_spec("bad.json", text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TrajectorySpec, ShippedGraspSpecMeetsItsConstraints) {
  const std::filesystem::path file =
      std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "studies/trajectory_grasp.json";
  const TrajectorySpec spec = load_trajectory_spec(file);
  ASSERT_EQ(spec.problem.segments(), 4);
  const MinSnapResult res = solve_trajectory_spec(spec, file);
  EXPECT_LT(res.constraint_residual, 1e-9);
  // The grasp velocity of thesis Fig. 4-4 at t_g = 2.5 s, rest at the ends.
  EXPECT_LT((res.trajectory.evaluate(2.5, 1).head<3>() - Eigen::Vector3d(0.5, 0, -0.125)).norm(),
            1e-9);
  EXPECT_LT(res.trajectory.evaluate(0.0, 1).norm() + res.trajectory.evaluate(5.5, 2).norm(), 1e-9);
}

TEST(TrajectorySpec, BadSpecsNameFileAndField) {
  EXPECT_NE(error_of(R"({"waypoints": [{"t": 0, "p": [0,0,0]}, {"t": 0, "p": [1,0,0]}]})")
                .find("waypoints[1].t"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"waypoints": [{"t": 0, "p": [0,0,0]}, {"t": 1}]})").find("waypoints[1].p"),
            std::string::npos);
  EXPECT_NE(
      error_of(R"({"waypoints": [{"t": 0, "p": [0,0,0]}, {"t": 1, "p": [1,0,0], "vel": [0,0,0]}]})")
          .find("vel"),
      std::string::npos);
  EXPECT_NE(
      error_of(R"({"degree": 8, "waypoints": [{"t": 0, "p": [0,0,0]}, {"t": 1, "p": [1,0,0]}]})")
          .find("degree"),
      std::string::npos);
  EXPECT_NE(error_of(R"({"waypoints": [{"t": 0, "p": [0,0,0]}]})").find("waypoints"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"waypoints": [{"t": 0, "p": [0,0]}, {"t": 1, "p": [1,0,0]}]})")
                .find("waypoints[0].p"),
            std::string::npos);
}

TEST(TrajectorySpec, CliWritesOutputsAndExitsTwoOnBadInput) {
  // Its own folder: this test once relied on another test having created the spec folder.
  const test::TempDir dir("softdrone_trajectory_cli");
  const std::string good =
      (std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "studies/trajectory_grasp.json").string();
  const auto h5 = dir / "t.h5", csv = dir / "t.csv";
  EXPECT_EQ(test::run_cli("trajectory " + good + " --out " + h5.string() + " --csv " +
                          csv.string() + " --json")
                .exit_code,
            0);
  EXPECT_TRUE(std::filesystem::exists(h5));
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,x,y,z,vx,vy,vz,ax,ay,az,yaw,yaw_rate");
  const auto bad = write_spec("repeated.json",
                              R"({"waypoints": [{"t": 0, "p": [0,0,0]}, {"t": 0, "p": [0,0,0]}]})");
  const auto bad_out = dir / "never.h5";
  EXPECT_EQ(test::run_cli("trajectory " + bad.string() + " --out " + bad_out.string()).exit_code,
            2);
  EXPECT_FALSE(std::filesystem::exists(bad_out));  // nothing written on rejected input
}

}  // namespace
}  // namespace softdrone
