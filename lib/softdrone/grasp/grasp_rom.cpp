#include "softdrone/grasp/grasp_rom.hpp"

#include <optional>

namespace softdrone {
namespace {
// The contact force of the grasp training at 1 MPa (N): Design 2's, whose trials it was tuned on.
constexpr double kContactForceAtOneMegapascal = 2.0;
}  // namespace

RomTrainingOptions grasp_rom_training_options(const FemScene& scene) {
  RomTrainingOptions options;
  set_rest_length_box(options, scene, std::nullopt, "rom");
  options.samples = 24;
  options.modes = 40;
  options.contact_points = 12;
  // H^-1 f scales as 1/E: the same relative force deforms every material alike.
  options.contact_force = kContactForceAtOneMegapascal * scene.material.youngs_modulus / 1e6;
  return options;
}

LoadedRom load_grasp_rom(const std::string& choice, const FemScene& scene,
                         const std::function<void(const std::string&)>& progress,
                         const std::function<bool()>& cancel) {
  if (choice != kAutoRom) return load_rom(choice, scene, progress, cancel);
  RomTrainingOptions options = grasp_rom_training_options(scene);
  options.progress = progress;
  options.cancel = cancel;
  return cached_rom(auto_rom_path(scene, "grasp"), scene, options);
}

}  // namespace softdrone
