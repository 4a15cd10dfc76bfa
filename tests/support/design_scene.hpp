#pragma once
// A scene file of the shipped Design 2 (geometry/design2.json; Dragon Skin 30, mount pins at
// 1e6 N/m, the design's tendon routing at 1e4 N/m) for tests that need real fingers.
#include <filesystem>
#include <fstream>
#include <string>

#include "support/temp_dir.hpp"

namespace softdrone::test {

// Writes DIR/design2_scene.json: MESH_KEYS added to its "mesh" object (e.g. "\"fingers\": [0, 2]"),
// element order ORDER, the four REST_LENGTHS ("0.19, 0.19, 0.208, 0.208", m) and TENDON_KEYS
// added to its "tendons" object (e.g. "\"anchor_radius_m\": 0.003").
inline std::filesystem::path write_design2_scene(const TempDir& dir, const std::string& mesh_keys,
                                                 int order, const std::string& rest_lengths,
                                                 const std::string& tendon_keys = "") {
  const auto path = dir / "design2_scene.json";
  const std::string design =
      (std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry/design2.json").string();
  std::ofstream(path) << R"({"mesh": {"design": ")" << design << "\""
                      << (mesh_keys.empty() ? "" : ", " + mesh_keys) << R"(},
    "element_order": )"
                      << order << R"(,
    "material": {"youngs_modulus": 1.0e6, "poisson_ratio": 0.25, "density": 1000},
    "pins": "mount", "pin_stiffness": 1.0e6,
    "tendons": {"routing": "design", "stiffness": 1.0e4, "rest_lengths": [)"
                      << rest_lengths << "]" << (tendon_keys.empty() ? "" : ", " + tendon_keys)
                      << "}}";
  return path;
}

}  // namespace softdrone::test
