#include "softdrone/rom/rom_choice.hpp"

#include <cstdlib>
#include <optional>

#include "softdrone/io/input_error.hpp"
#include "softdrone/rom/finger_frame.hpp"
#include "softdrone/rom/reduced_model_file.hpp"
#include "softdrone/rom/rom_training.hpp"

namespace softdrone {

std::string chosen_rom(const std::string& option, bool full, const FemScene& scene) {
  if (full && !option.empty()) throw InputError("", "--full", "excludes --rom");
  if (full) return {};
  return option.empty() ? scene.rom.string() : option;
}

std::filesystem::path auto_rom_path(const FemScene& scene, const std::string& purpose) {
  if (scene.bodies.empty()) throw InputError("", "rom", "\"auto\": the scene has no finger");
  std::filesystem::path cache;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') {
    cache = xdg;
  } else if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    cache = std::filesystem::path(home) / ".cache";
  } else {
    throw InputError("", "rom",
                     "\"auto\" caches in $XDG_CACHE_HOME or ~/.cache, and neither is set");
  }
  return cache / "softdrone" / "rom" /
         (scene_body_fingerprint(scene, 0) + (purpose.empty() ? "" : "-" + purpose) + ".h5");
}

LoadedRom load_rom(const std::string& choice, const FemScene& scene,
                   const std::function<void(const std::string&)>& progress,
                   const std::function<bool()>& cancel) {
  LoadedRom out;
  if (choice != kAutoRom) {
    out.file = choice;
    out.model = std::make_shared<const ReducedModel>(read_reduced_model(choice));
    return out;
  }
  RomTrainingOptions options;
  set_rest_length_box(options, scene, std::nullopt, "rom");
  options.progress = progress;
  options.cancel = cancel;
  return cached_rom(auto_rom_path(scene), scene, options);
}

LoadedRom cached_rom(const std::filesystem::path& path, const FemScene& scene,
                     const RomTrainingOptions& options) {
  LoadedRom out;
  out.file = path.string();
  if (std::filesystem::exists(path)) {
    out.model = std::make_shared<const ReducedModel>(read_reduced_model(path));
    if (options.progress) options.progress("rom auto: the cached model " + out.file);
    return out;
  }
  if (options.progress)
    options.progress("rom auto: no cached model of this finger; training one for " + out.file);
  ReducedModel model = train_reduced_model(scene, options);
  std::filesystem::create_directories(path.parent_path());
  write_reduced_model(path, model);
  out.model = std::make_shared<const ReducedModel>(std::move(model));
  out.trained = true;
  return out;
}

}  // namespace softdrone
