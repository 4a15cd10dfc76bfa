// softdrone design DESIGN.json [--json]: validates a design file and prints what follows from it.
#include <cmath>
#include <iostream>
#include <numbers>

#include "softdrone/geometry/finger_design.hpp"
#include "subcommand.hpp"

namespace softdrone::cli {
namespace {

nlohmann::json describe(const FingerDesign& d) {
  const auto s = d.segment_lengths();
  nlohmann::json joints = nlohmann::json::array();
  for (const auto& j : d.joints) {
    joints.push_back({{"position_m", j.position},
                      {"wedge_angle_deg", j.wedge_angle * 180.0 / std::numbers::pi},
                      {"depth_m", j.depth},
                      {"opening_m", 2.0 * j.half_width()}});
  }
  return {{"status", "valid"},
          {"name", d.name},
          {"length_m", d.length},
          {"metacarpal_length_m", d.metacarpal_length()},
          {"segment_lengths_m", {s[0], s[1], s[2], s[3]}},
          {"joints", joints},
          {"volume_m3", d.volume()},
          {"finger_count", d.finger_count}};
}

Action setup(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  app.add_option("DESIGN", *path, "Design file (JSON, SI units)")->required();
  app.add_flag("--json", *json, "Print one JSON object on stdout");
  return [path, json]() {
    const FingerDesign d = load_finger_design(*path);
    const nlohmann::json out = describe(d);
    if (*json) {
      print_json(out);
    } else {
      std::cout << d.name << ": valid; volume " << d.volume() * 1e6 << " cm^3, segments (mm)";
      for (double s : d.segment_lengths()) std::cout << ' ' << s * 1e3;
      std::cout << ", metacarpal from palm middle " << d.metacarpal_length() * 1e3 << " mm\n";
    }
    return 0;
  };
}

const Registrar registrar("design", "Validate a finger design file and print its derived sizes",
                          setup);
}  // namespace
}  // namespace softdrone::cli
