#include "softdrone/metrics/reach_study.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>

#include "softdrone/io/input_error.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {
const std::filesystem::path kSource(SOFTDRONE_SOURCE_DIR);
constexpr double kDeg = std::numbers::pi / 180.0;

std::filesystem::path write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

int exit_code(const std::string& args) {
  return test::run_cli(args).exit_code;
}

TEST(ReachStudy, TheShippedStudyReproducesFigure34) {
  const ReachStudy study = load_reach_study(kSource / "studies/design1_vs_design2.json");
  ASSERT_EQ(study.designs.size(), 3u);
  EXPECT_EQ(study.designs[0].name, "design2");
  EXPECT_EQ(study.designs[1].name, "even60");
  EXPECT_EQ(study.designs[2].name, "design1");
  const auto evaluations = evaluate_reach_study(study);
  const auto json = reach_designs_json(evaluations, study);
  ASSERT_EQ(json.size(), 3u);
  for (const auto& d : json) {
    EXPECT_EQ(d["joint1_deg"].size(), d["reach_m"].size());
    EXPECT_GT(d["workspace_m2"].get<double>(), 0.0);
  }
  // Design 2 reaches farther at 30 and 60 degrees (thesis: throughout, ~50% at 60 deg).
  const double d2_60 = json[0]["reach_at_deg_m"]["60"].get<double>();
  const double e_60 = json[1]["reach_at_deg_m"]["60"].get<double>();
  EXPECT_GT(d2_60, 1.3 * e_60);
  EXPECT_GT(json[0]["reach_at_deg_m"]["30"].get<double>(),
            json[1]["reach_at_deg_m"]["30"].get<double>());
  EXPECT_EQ(json[0]["stop_reason"], "contact");
  EXPECT_EQ(json[1]["stop_reason"], "joint_limit");
}

TEST(ReachStudy, InlineDesignsMatchTheirDesignFiles) {
  const test::TempDir dir("softdrone_reach_inline");
  const auto file = write(dir / "study.json", R"({
    "designs": [
      {"design": ")" + (kSource / "geometry/design2.json").string() +
                                                  R"(", "name": "from_file"},
      {"name": "inline", "length_m": 0.2, "palm_width_m": 0.14, "mount_angle_deg": 45,
       "segment_ratios": [3.5, 2.5, 1.5, 1], "joint_ranges_deg": [90, 90, 30]}
    ],
    "samples": 11, "joint1_max_deg": 50
  })");
  const ReachStudy study = load_reach_study(file);
  ASSERT_EQ(study.designs.size(), 2u);
  EXPECT_EQ(study.designs[0].name, "from_file");
  EXPECT_TRUE(study.designs[0].design.has_value());
  EXPECT_FALSE(study.designs[1].design.has_value());
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(study.designs[0].finger.segment_lengths[k],
                study.designs[1].finger.segment_lengths[k], 1e-15);
  }
  const auto e = evaluate_reach_study(study);
  EXPECT_EQ(e[1].kinematic.stop_reason, ReachStop::joint1_max);
  EXPECT_NEAR(e[1].kinematic.stop_joint1, 50 * kDeg, 1e-14);
  EXPECT_EQ(e[1].kinematic.reach.size(), 11u);
}

TEST(ReachStudy, BadStudiesNameTheFieldAndTheAllowedRange) {
  const test::TempDir dir("softdrone_reach_bad");
  auto message = [&](const std::string& text) {
    const auto file = write(dir / "bad.json", text);
    try {
      load_reach_study(file);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string base =
      R"("name": "x", "length_m": 0.2, "palm_width_m": 0.14, "segment_ratios": [3.5, 2.5, 1.5, 1])";
  // No joints at all.
  std::string m = message(R"({"designs": [{)" + base + R"(, "joint_ranges_deg": []}]})");
  EXPECT_NE(m.find("joint_ranges_deg"), std::string::npos) << m;
  EXPECT_NE(m.find("expected 3"), std::string::npos) << m;
  // A zero range of motion.
  m = message(R"({"designs": [{)" + base + R"(, "joint_ranges_deg": [90, 0, 30]}]})");
  EXPECT_NE(m.find("joint_ranges_deg"), std::string::npos) << m;
  EXPECT_NE(m.find("(0, 180)"), std::string::npos) << m;
  // Unknown keys, empty lists, a metacarpal shorter than half the palm.
  m = message(R"({"designs": [{)" + base + R"(, "joint_ranges_deg": [90, 90, 30], "colour": 1}]})");
  EXPECT_NE(m.find("colour"), std::string::npos) << m;
  EXPECT_NE(message(R"({"designs": []})").find("designs"), std::string::npos);
  m = message(R"({"designs": [{"name": "x", "length_m": 0.2, "palm_width_m": 0.14,
      "segment_ratios": [0.5, 2.5, 1.5, 1], "joint_ranges_deg": [90, 90, 30]}]})");
  EXPECT_NE(m.find("segment_ratios"), std::string::npos) << m;
  EXPECT_NE(m.find("must exceed"), std::string::npos) << m;
  m = message(R"({"designs": [{"design": "../nowhere.json"}]})");
  EXPECT_NE(m.find("nowhere.json"), std::string::npos) << m;
  m = message(R"({"designs": [{)" + base +
              R"(, "joint_ranges_deg": [90, 90, 30]}], "samples": 1})");
  EXPECT_NE(m.find("samples"), std::string::npos) << m;
}

TEST(ReachCli, WritesJsonCsvAndPlots) {
  const test::TempDir out("softdrone_reach_cli");
  const std::string args = "reach " + (kSource / "geometry/design2.json").string() + " --vs " +
                           (kSource / "geometry/even60.json").string() + " --samples 41 --out " +
                           out.string() + " --json";
  const auto r = test::run_cli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json["status"], "ok");
  ASSERT_EQ(json["designs"].size(), 2u);
  for (const auto& d : json["designs"]) {
    for (const char* key : {"name", "joint1_deg", "reach_m", "workspace_m2",
                            "longest_rigid_segment_m", "stop_reason", "stop_joint1_deg"}) {
      EXPECT_TRUE(d.contains(key)) << key;
    }
    EXPECT_EQ(d["reach_m"].size(), 41u);
  }
  for (const char* file : {"reach.json", "reach_curves.csv", "reach_vs_joint1.png",
                           "fingertip_paths.png", "design2_motion.png", "even60_motion.png"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
    EXPECT_GT(std::filesystem::file_size(out / file), 0u) << file;
  }
  std::ifstream csv(out / "reach_curves.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "design,model,sample,joint1_deg,reach_m,tip_x_m,tip_z_m");
}

TEST(ReachCli, BadInputExitsWithTwoAndWritesNothing) {
  const test::TempDir dir("softdrone_reach_cli_bad");
  const auto out = dir / "out";
  // A design file without joints.
  std::ifstream in(kSource / "geometry/design2.json");
  std::stringstream ss;
  ss << in.rdbuf();
  auto design = nlohmann::json::parse(ss.str());
  design["joints"] = nlohmann::json::array();
  write(dir / "no_joints.json", design.dump());
  const auto r =
      test::run_cli("reach " + (dir / "no_joints.json").string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no_joints.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("joints"), std::string::npos) << r.err;
  // A zero range of motion.
  design = nlohmann::json::parse(ss.str());
  design["joints"][1]["wedge_angle_deg"] = 0;
  write(dir / "zero_range.json", design.dump());
  EXPECT_EQ(exit_code("reach " + (dir / "zero_range.json").string() + " --out " + out.string()), 2);
  EXPECT_EQ(exit_code("reach " + (kSource / "geometry/design2.json").string() +
                      " --samples 1 --out " + out.string()),
            2);
  EXPECT_EQ(exit_code("reach --out " + out.string()), 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace softdrone
