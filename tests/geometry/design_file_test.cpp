// The design file reader and writer through the design parameter registry
// (design_parameter_registry.hpp): what the writer writes reads back to the same design and the
// same text, the file's spellings (bridge_m, omitted keys) read as before, and bad values are
// refused naming the file, the field and the allowed range.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>

#include "softdrone/geometry/design_parameter_registry.hpp"
#include "softdrone/geometry/design_writer.hpp"
#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/io/input_error.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {
namespace fs = std::filesystem;
const fs::path kGeometry = fs::path(SOFTDRONE_SOURCE_DIR) / "geometry";

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes design2.json with EDIT applied as NAME.json in DIR.
fs::path design2_variant(const fs::path& dir, const std::string& name,
                         const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json j = nlohmann::json::parse(text_of(kGeometry / "design2.json"));
  edit(j);
  const fs::path p = dir / (name + ".json");
  std::ofstream(p) << j.dump(2);
  return p;
}

TEST(DesignFile, WrittenShippedDesignsReadBackToTheSameDesignAndText) {
  const test::TempDir dir("softdrone_design_file");
  for (const char* name :
       {"design1.json", "design2.json", "even60.json", "optimized/design2_optimized.json"}) {
    SCOPED_TRACE(name);
    const FingerDesign d = load_finger_design(kGeometry / name);
    const fs::path p = dir / "written.json";
    write_finger_design(p, d, "round trip");
    const std::string text = text_of(p);
    const FingerDesign back = load_finger_design(p);
    EXPECT_EQ(back.name, d.name);
    for (const auto& parameter : design_parameters()) {
      if (parameter.file_key.empty()) continue;
      EXPECT_EQ(parameter.get({back, {}}), parameter.get({d, {}})) << parameter.name;
    }
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(back.joints[i].position, d.joints[i].position, 1e-15);
    }
    EXPECT_EQ(back.segment_ratios, d.segment_ratios);
    EXPECT_NEAR(back.volume(), d.volume(), 1e-18);
    write_finger_design(p, back, "round trip");
    EXPECT_EQ(text_of(p), text);
  }
}

TEST(DesignFile, BridgeOmittedAngleAndExplicitPositionRead) {
  const test::TempDir dir("softdrone_design_file");
  const FingerDesign d = load_finger_design(design2_variant(dir, "spellings", [](auto& j) {
    j["joints"][0].erase("depth_m");
    j["joints"][0]["bridge_m"] = 0.01;
    j["joints"][1]["position_m"] = 0.1;
    j["palm"].erase("mount_angle_deg");
  }));
  EXPECT_NEAR(d.joints[0].depth, 0.025 - 0.01, 1e-15);
  EXPECT_EQ(d.joints[1].position, 0.1);
  EXPECT_EQ(d.joints[2].position, d.ratio_joint_positions()[2]);
  EXPECT_NEAR(d.mount_angle, std::atan(1.0), 1e-15);  // the default, 45 degrees
  // Written back: the depth, the angle and the moved joint's position are explicit.
  const nlohmann::json j = design_to_json(d);
  EXPECT_NEAR(j["joints"][0]["depth_m"].get<double>(), 0.015, 1e-15);
  EXPECT_EQ(j["palm"]["mount_angle_deg"].get<double>(), 45.0);
  EXPECT_EQ(j["joints"][1]["position_m"].get<double>(), 0.1);
  EXPECT_FALSE(j["joints"][0].contains("position_m"));
}

// The variant of design2.json with EDIT is refused naming the file and every one of WORDS.
void expect_refused(const std::string& name, const std::function<void(nlohmann::json&)>& edit,
                    const std::vector<std::string>& words) {
  const test::TempDir dir("softdrone_design_file");
  const fs::path p = design2_variant(dir, name, edit);
  try {
    (void)load_finger_design(p);
    ADD_FAILURE() << name << " accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(p.string()), std::string::npos) << what;
    for (const auto& w : words) EXPECT_NE(what.find(w), std::string::npos) << w << ": " << what;
  }
}

TEST(DesignFile, BadValuesNameTheFileFieldAndRange) {
  expect_refused("mount", [](auto& j) { j["palm"]["mount_angle_deg"] = 90.0; },
                 {"palm.mount_angle_deg", "(0, 90)"});
  expect_refused("ratio", [](auto& j) { j["segment_ratios"]["distal"] = 0.0; },
                 {"segment_ratios.distal", "(0, inf)"});
  expect_refused("depth", [](auto& j) { j["joints"][1]["depth_m"] = 0.03; },
                 {"joints[1].depth_m", "(0, thickness = 25 mm)"});
  expect_refused("bridge", [](auto& j) { j["joints"][2]["bridge_m"] = 0.01; },
                 {"joints[2]", "exactly one of depth_m"});
  expect_refused("thin",
                 [](auto& j) {
                   j["joints"][2].erase("depth_m");
                   j["joints"][2]["bridge_m"] = 0.03;
                 },
                 {"joints[2].bridge_m", "(0, 0.025)"});
  expect_refused("typo", [](auto& j) { j["segment_ratios"]["distl"] = 1.0; },
                 {"segment_ratios.distl", "unknown key"});
  expect_refused("missing", [](auto& j) { j["finger"].erase("width_m"); }, {"finger.width_m"});
}

}  // namespace
}  // namespace softdrone
