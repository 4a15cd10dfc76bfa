// softdrone export-mold DESIGN.json --out DIR [--wall M] [--clearance M] [--json]: the two-part
// casting mold of a finger (lib/softdrone/mold), written as laid-flat STL parts, a VTU preview and
// JSON.
#include <iostream>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/mold/mold.hpp"
#include "subcommand.hpp"

namespace softdrone::cli {
namespace {

Action setup(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto options = std::make_shared<MoldOptions>();
  app.add_option("DESIGN", *path, "Design file (JSON, SI units)")->required();
  app.add_option("--out", *out, "Output folder (created)")->required();
  app.add_option("--wall", options->wall, "Mold wall and plate thickness (m)")
      ->capture_default_str();
  app.add_option("--clearance", options->clearance,
                 "Gap between mating surfaces: keys in sockets, tubes in holes (m)")
      ->capture_default_str();
  app.add_option("--key-diameter", options->key_diameter,
                 "Base diameter of the conical registration keys (m)")
      ->capture_default_str();
  app.add_option("--tube-diameter", options->tube_diameter,
                 "Outer diameter of the nylon tendon tubes (m)")
      ->capture_default_str();
  app.add_option("--spout-diameter", options->spout_diameter, "Pour spout diameter (m)")
      ->capture_default_str();
  app.add_option("--vent-diameter", options->vent_diameter, "Vent diameter (m)")
      ->capture_default_str();
  app.add_option("--pilot-diameter", options->pilot_diameter,
                 "Rod forming the mount screw's pilot hole, 0 for none (m)")
      ->capture_default_str();
  app.add_flag("--json", *json, "Print one JSON object on stdout");
  return [path, out, json, options]() {
    const FingerDesign design = load_finger_design(*path);
    // Rejected options throw InputError here, before anything is written.
    validate_mold_options(*options, design);
    log_info("building the mold of " + design.name + " (corefinement, exact constructions)");
    const Mold mold = make_mold(design, *options);
    const nlohmann::json report = write_mold(mold, *out);
    if (*json) {
      print_json(report);
    } else {
      std::cout << design.name << ": mold " << report["status"].get<std::string>() << " ("
                << mold.status << "); silicone " << report["silicone_volume_ml"].get<double>()
                << " ml = " << report["silicone_mass_g"].get<double>()
                << " g Dragon Skin 30; parts:";
      for (const auto& part : report["parts"]) {
        std::cout << ' ' << part["file"].get<std::string>();
      }
      std::cout << " in " << *out << " (" << mold.seconds << " s)\n";
    }
    return mold.valid ? 0 : 1;
  };
}

const Registrar registrar("export-mold",
                          "Export a two-part casting mold (STL per part, VTU preview, JSON) for a "
                          "finger design",
                          setup);
}  // namespace
}  // namespace softdrone::cli
