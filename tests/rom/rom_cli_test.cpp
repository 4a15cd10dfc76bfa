// softdrone rom train and solve --rom (tools/rom.cpp, tools/solve.cpp) on a coarse Design 2
// gripper: the trained model's JSON summary, a reduced solve whose fingertips agree with the
// full solve's and whose report carries the certificate, an IK on the reduced model that lowers
// its objective inside the winch travel, a grasp plan on it (plan-grasp --rom), a ROM of
// another material refused with exit 2, and a missing ROM file named in the error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"
#include "support/design_scene.hpp"

namespace softdrone {
namespace {

TEST(RomCli, TrainSolveAndRefuseAnotherFinger) {
  const test::TempDir dir("softdrone_rom_cli");
  const auto scene = test::write_design2_scene(
      dir, R"("fingers": [0, 1, 2, 3], "edge_length_m": 0.016, "facet_distance_m": 0.002)", 1,
      "0.205, 0.214, 0.192, 0.200");
  const auto rom = dir / "finger.rom.h5";
  const test::CliResult train =
      test::run_cli("rom train '" + scene.string() + "' --out '" + rom.string() +
                    "' --samples 8 --validation 1 --rest-length-range 0.185,0.22 --json");
  ASSERT_EQ(train.exit_code, 0) << train.err;
  const nlohmann::json t = nlohmann::json::parse(train.out);
  EXPECT_GE(t["modes"].get<int>(), 2);
  EXPECT_LT(t["sampled_elements"].get<int>(), t["elements"].get<int>());
  EXPECT_EQ(t["training_samples"].get<int>(), 8);
  EXPECT_EQ(t["validation_samples"].get<int>(), 1);
  EXPECT_NE(train.err.find("rom train: training sample 8/8"), std::string::npos) << train.err;
  ASSERT_TRUE(std::filesystem::exists(rom));

  const test::CliResult full = test::run_cli("solve '" + scene.string() + "' --out '" +
                                             (dir / "full.h5").string() + "' --json");
  const test::CliResult reduced =
      test::run_cli("solve '" + scene.string() + "' --out '" + (dir / "rom.h5").string() +
                    "' --rom '" + rom.string() + "' --json");
  ASSERT_EQ(full.exit_code, 0) << full.err;
  ASSERT_EQ(reduced.exit_code, 0) << reduced.err;
  const nlohmann::json f = nlohmann::json::parse(full.out), r = nlohmann::json::parse(reduced.out);
  EXPECT_EQ(r["model"], "rom");
  EXPECT_EQ(f["model"], "fem");
  EXPECT_FALSE(r["rom"]["extrapolated"].get<bool>());
  EXPECT_GT(r["rom"]["certificate_min_volume_ratio"].get<double>(), 0.0);
  EXPECT_GT(r["rom"]["certificate_residual"].get<double>(), 0.0);
  ASSERT_EQ(f["fingertips"].size(), r["fingertips"].size());
  for (std::size_t k = 0; k < f["fingertips"].size(); ++k)
    for (std::size_t c = 0; c < 3; ++c)
      EXPECT_NEAR(r["fingertips"][k][c].get<double>(), f["fingertips"][k][c].get<double>(), 3e-3);
  EXPECT_TRUE(std::filesystem::exists(dir / "rom.h5"));

  // The IK on the reduced model: its answer inside the winch travel, certified by the full model.
  const test::CliResult ik =
      test::run_cli("ik '" + scene.string() + "' --objective grasp --target 0,0,-0.15 --rom '" +
                    rom.string() + "' --max-iterations 20 --json");
  ASSERT_TRUE(ik.exit_code == 0 || ik.exit_code == 1) << ik.err;
  const nlohmann::json k = nlohmann::json::parse(ik.out);
  EXPECT_EQ(k["model"], "rom");
  EXPECT_GT(k["solves"].get<int>(), 0);
  EXPECT_GT(k["rom"]["certificate_min_volume_ratio"].get<double>(), 0.0);
  for (const auto& l : k["rest_lengths_m"]) {
    EXPECT_GE(l.get<double>(), 0.150 - 1e-12);
    EXPECT_LE(l.get<double>(), 0.255 + 1e-12);
  }
  EXPECT_LT(k["objective"].get<double>(), k["initial_objective"].get<double>());

  // --polish: the full FEM at the answer from the reduced state; its shift is the distance
  // between the two fingertip sets it reports.
  const test::CliResult polished =
      test::run_cli("ik '" + scene.string() + "' --objective grasp --target 0,0,-0.15 --rom '" +
                    rom.string() + "' --max-iterations 20 --polish --json");
  ASSERT_TRUE(polished.exit_code == 0 || polished.exit_code == 1) << polished.err;
  const nlohmann::json pk = nlohmann::json::parse(polished.out);
  const nlohmann::json& polish = pk["polish"];
  ASSERT_EQ(polish["status"], "converged") << polished.err;
  EXPECT_EQ(pk["rest_lengths_m"], k["rest_lengths_m"]);
  double shift = 0.0;
  for (std::size_t tip = 0; tip < pk["fingertips"].size(); ++tip) {
    double d2 = 0.0;
    for (std::size_t c = 0; c < 3; ++c) {
      const double d =
          polish["fingertips"][tip][c].get<double>() - pk["fingertips"][tip][c].get<double>();
      d2 += d * d;
    }
    shift = std::max(shift, std::sqrt(d2));
  }
  EXPECT_NEAR(polish["fingertip_shift_m"].get<double>(), shift, 1e-12);
  // The coarse 8-sample ROM against its own full model, where it was trained (the grasp IK
  // pulls the flexors below the box: 53 mm apart there, and so reported).
  if (!pk["rom"]["extrapolated"].get<bool>()) {
    EXPECT_LT(shift, 5e-3);
  }
  EXPECT_EQ(test::run_cli("ik '" + scene.string() +
                          "' --objective grasp --target 0,0,-0.15 "
                          "--polish")
                .exit_code,
            2);

  // The shipped straight-line plan on the reduced model: both IKs, the files, the certificate.
  const auto plan = dir / "plan.json";
  std::ofstream(plan) << R"({"design": ")" << SOFTDRONE_SOURCE_DIR << R"(/geometry/design2.json",
    "scene": ")" << scene.string()
                      << R"(", "target_m": [0, 0, 0], "grasp_time_s": 2.0,
    "trajectory": {"straight_line": {"start_m": [-2, 0, 0.15], "end_m": [0, 0, 0.15]}},
    "initial_rest_lengths_m": [0.205, 0.214, 0.192, 0.200], "vtu_frames": 3})";
  const test::CliResult planned =
      test::run_cli("plan-grasp '" + plan.string() + "' --out '" + (dir / "plan").string() +
                    "' --rom '" + rom.string() + "' --json");
  ASSERT_EQ(planned.exit_code, 0) << planned.err;
  const nlohmann::json p = nlohmann::json::parse(planned.out);
  EXPECT_EQ(p["model"], "rom");
  EXPECT_GT(p["rom"]["certificate_min_volume_ratio"].get<double>(), 0.0);
  EXPECT_TRUE(std::filesystem::exists(dir / "plan" / "setpoints.bin"));
  for (const char* stage : {"approach", "grasp"})
    EXPECT_LT(p[stage]["objective"].get<double>(), p[stage]["initial_objective"].get<double>())
        << stage;
  // A reduced model needs the plan's scene.
  const auto sceneless = dir / "sceneless.json";
  std::ofstream(sceneless) << R"({"design": ")" << SOFTDRONE_SOURCE_DIR
                           << R"(/geometry/design2.json", "rom": ")" << rom.string()
                           << R"(", "target_m": [0, 0, 0], "grasp_time_s": 2.0,
    "trajectory": {"straight_line": {"start_m": [-2, 0, 0.15], "end_m": [0, 0, 0.15]}}})";
  const test::CliResult no_scene = test::run_cli("plan-grasp '" + sceneless.string() + "' --out '" +
                                                 (dir / "p2").string() + "'");
  EXPECT_EQ(no_scene.exit_code, 2);
  EXPECT_NE(no_scene.err.find("sceneless.json: rom"), std::string::npos) << no_scene.err;

  // Another material: another finger.
  std::string text;
  {
    std::ifstream in(scene);
    std::stringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  const auto at = text.find("1.0e6, \"poisson_ratio\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 5, "2.0e6");
  const auto stiffer = dir / "stiffer_scene.json";
  std::ofstream(stiffer) << text;
  const test::CliResult refused =
      test::run_cli("solve '" + stiffer.string() + "' --out '" + (dir / "refused.h5").string() +
                    "' --rom '" + rom.string() + "'");
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find(t["fingerprint"].get<std::string>()), std::string::npos)
      << refused.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "refused.h5"));
  const test::CliResult missing =
      test::run_cli("solve '" + scene.string() + "' --out '" + (dir / "m.h5").string() +
                    "' --rom '" + (dir / "none.h5").string() + "'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("none.h5"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace softdrone
