// The `softdrone mesh` subcommand as a user runs it: outputs, --json, and for each class of bad
// design or mesh file, a message naming the file and field, exit code 2 and nothing written.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace softdrone {
namespace {
namespace fs = std::filesystem;
using test::run_cli;

TEST(MeshCli, WritesAllOutputsAndReportsQuality) {
  const test::TempDir tmp("softdrone_mesh_cli");
  const fs::path out = tmp / "ok";
  const auto r = run_cli("mesh '" + (test::kGeometry / "design2.json").string() + "' --out '" +
                         out.string() + "' --edge-length 0.008 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // exactly one JSON object on stdout
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_GT(j.at("nodes").get<int>(), 100);
  EXPECT_GT(j.at("tets").get<int>(), 100);
  EXPECT_NEAR(j.at("volume_m3").get<double>(), test::design2().volume(),
              0.005 * test::design2().volume());
  EXPECT_GT(j.at("min_dihedral_deg").get<double>(), 0.0);
  // The histogram holds all six angles of every tet; the slivers are counted.
  int angles = 0;
  for (const auto& bin : j.at("dihedral_histogram_10deg")) angles += bin.get<int>();
  EXPECT_EQ(angles, 6 * j.at("tets").get<int>());
  EXPECT_EQ(j.at("tets_below_10_deg").get<int>() > 0,
            j.at("min_dihedral_deg").get<double>() < 10.0);
  EXPECT_TRUE(j.contains("max_dihedral_deg"));
  EXPECT_TRUE(j.contains("max_radius_edge_ratio"));
  for (const char* f :
       {"finger.stl", "mesh.vtu", "mesh.msh", "mesh.mesh", "mesh.h5", "gripper.vtu"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  // The written .msh converts back through the CLI (mesh-file mode).
  const fs::path again = tmp / "convert";
  const auto c =
      run_cli("mesh '" + (out / "mesh.msh").string() + "' --out '" + again.string() + "' --json");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto k = nlohmann::json::parse(c.out);
  EXPECT_EQ(k.at("nodes"), j.at("nodes"));
  EXPECT_EQ(k.at("tendon_count"), 4);
  fs::remove_all(out);
  fs::remove_all(again);
}

// Writes design2.json with EDIT applied to a temporary file and runs the CLI on it.
void expect_design_rejected(const std::string& name,
                            const std::function<void(nlohmann::json&)>& edit,
                            const std::vector<std::string>& words) {
  nlohmann::json design;
  std::ifstream(test::kGeometry / "design2.json") >> design;
  edit(design);
  const test::TempDir dir("softdrone_mesh_cli");
  const fs::path file = dir / (name + ".json");
  std::ofstream(file) << design.dump(2);
  const fs::path out = dir / "out";
  const auto r = run_cli("mesh '" + file.string() + "' --out '" + out.string() + "' --json");
  EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
  EXPECT_NE(r.err.find(file.string()), std::string::npos) << name << ": " << r.err;
  for (const auto& w : words) EXPECT_NE(r.err.find(w), std::string::npos) << name << ": " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(out)) << name << ": something was written";
}

TEST(MeshCli, NonPositiveSize) {
  expect_design_rejected("length", [](auto& d) { d["finger"]["length_m"] = 0.0; },
                         {"finger.length_m", "(0, inf)"});
}
TEST(MeshCli, BadRatio) {
  expect_design_rejected("ratio", [](auto& d) { d["segment_ratios"]["proximal"] = -1.0; },
                         {"segment_ratios.proximal", "(0, inf)"});
}
TEST(MeshCli, CutoutDeeperThanFinger) {
  expect_design_rejected("deep", [](auto& d) { d["joints"][0]["depth_m"] = 0.03; },
                         {"joints[0].depth_m"});
}
TEST(MeshCli, CutoutWiderThanSegment) {
  expect_design_rejected("wide", [](auto& d) { d["joints"][2]["wedge_angle_deg"] = 170.0; },
                         {"joints[2]", "wider"});
}
TEST(MeshCli, OverlappingCutouts) {
  // Moving joint 1 next to joint 0 (13.8 mm apart): each 25 mm opening fits its segments
  // alone, but the two openings overlap.
  expect_design_rejected("overlap", [](auto& d) { d["joints"][1]["position_m"] = 0.055; },
                         {"joints[1]", "overlaps the cutout of joints[0]"});
}
TEST(MeshCli, WedgeAngleOutsideOpenInterval) {
  expect_design_rejected("wedge", [](auto& d) { d["joints"][0]["wedge_angle_deg"] = 180.0; },
                         {"joints[0].wedge_angle_deg", "(0, 180)"});
}
TEST(MeshCli, TendonOffsetOutsideBody) {
  expect_design_rejected("tendon", [](auto& d) { d["tendons"]["flexor_offset_m"] = 0.03; },
                         {"tendons.flexor_offset_m", "outside the body"});
}
TEST(MeshCli, UnknownKey) {
  expect_design_rejected("typo", [](auto& d) { d["finger"]["lenght_m"] = 0.2; },
                         {"finger.lenght_m", "unknown key"});
}
TEST(MeshCli, WrongJsonType) {
  expect_design_rejected("type", [](auto& d) { d["finger"]["width_m"] = "wide"; },
                         {"finger.width_m"});
}
TEST(MeshCli, UnreadableFile) {
  const test::TempDir tmp("softdrone_mesh_cli");
  const fs::path out = tmp / "missing";
  const std::string missing = "/nonexistent/softdrone/design.json";
  const auto r = run_cli("mesh " + missing + " --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}
// Meshing Design 2 with OPTION set to VALUE is refused (exit 2, naming the option, no output).
void expect_option_rejected(const std::string& option, const std::string& value) {
  const test::TempDir tmp("softdrone_mesh_cli");
  const fs::path out = tmp / "out";
  const auto r = run_cli("mesh '" + (test::kGeometry / "design2.json").string() + "' --out '" +
                         out.string() + "' " + option + " " + value);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(option), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}
TEST(MeshCli, BadSliverBoundOption) {
  expect_option_rejected("--sliver-bound-deg", "75");
}
TEST(MeshCli, BadEdgeLengthOption) {
  expect_option_rejected("--edge-length", "-1");
}

void expect_mesh_rejected(const std::string& file, const std::string& line,
                          const std::string& words) {
  const fs::path path = test::kMeshData / file;
  const test::TempDir tmp("softdrone_mesh_cli");
  const fs::path out = tmp / "out";
  const auto r = run_cli("mesh '" + path.string() + "' --out '" + out.string() + "' --json");
  EXPECT_EQ(r.exit_code, 2) << file << ": " << r.err;
  EXPECT_NE(r.err.find(path.string() + ": " + line), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << file << ": something was written";
}

TEST(MeshCli, MshWrongCount) {
  expect_mesh_rejected("wrong_count.msh", "line 5", "declares 5 nodes");
}
TEST(MeshCli, MshBadIndex) {
  expect_mesh_rejected("bad_index.msh", "line 19", "node 99");
}
TEST(MeshCli, MshNonTetElement) {
  expect_mesh_rejected("hexahedron.msh", "line 17", "hexahedron");
}
TEST(MeshCli, MeditWrongCount) {
  expect_mesh_rejected("wrong_count.mesh", "line 12", "count");
}
TEST(MeshCli, MeditBadIndex) {
  expect_mesh_rejected("bad_index.mesh", "line 11", "out of range");
}
TEST(MeshCli, MeditNonTetElement) {
  expect_mesh_rejected("hexahedron.mesh", "line 13", "Hexahedra");
}
}  // namespace
}  // namespace softdrone
