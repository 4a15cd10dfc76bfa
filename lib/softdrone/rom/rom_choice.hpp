#pragma once
// Which reduced model a loop runs on (docs/rom.md "Choosing the model"): none with --full, else
// the command's --rom, else the scene's "rom" key. A choice is a ROM file or "auto": the model
// trained with the default options (the design's winch travel) and cached by the finger's
// fingerprint under the user's cache folder ($XDG_CACHE_HOME/softdrone/rom, else
// ~/.cache/softdrone/rom), trained once at its first use.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/rom/reduced_model.hpp"
#include "softdrone/rom/rom_training.hpp"

namespace softdrone {

inline constexpr const char* kAutoRom = "auto";

// A command's choice: its --rom (a file or "auto"; empty: not given) and --full.
struct ModelChoice {
  std::string rom;
  bool full = false;
};

// The ROM file or "auto" a command solves on: empty with FULL, else OPTION (its --rom), else the
// scene's "rom"; InputError naming --full for both --full and --rom.
std::string chosen_rom(const std::string& option, bool full, const FemScene& scene);
inline std::string chosen_rom(const ModelChoice& choice, const FemScene& scene) {
  return chosen_rom(choice.rom, choice.full, scene);
}

// Where "auto" keeps the model of SCENE's finger: the cache folder / <fingerprint>.h5, or
// <fingerprint>-<PURPOSE>.h5 for a model trained over another box (the reach sweep's).
// InputError if neither XDG_CACHE_HOME nor HOME is set.
std::filesystem::path auto_rom_path(const FemScene& scene, const std::string& purpose = "");

struct LoadedRom {
  std::string file;  // the file read (the cache file for "auto")
  std::shared_ptr<const ReducedModel> model;
  bool trained = false;  // "auto" trained it now (it was not in the cache)
};

// The model of CHOICE (a path, or "auto") for SCENE's finger. "auto" reads the cache file, or
// trains with the default RomTrainingOptions (PROGRESS: one line per stage; CANCEL polled) and
// writes it there atomically first. A file's fingerprint is checked by whoever solves on it.
LoadedRom load_rom(const std::string& choice, const FemScene& scene,
                   const std::function<void(const std::string&)>& progress = {},
                   const std::function<bool()>& cancel = {});

// The model in the cache file PATH, or trained on SCENE with OPTIONS (its progress and cancel
// included) and written there atomically first.
LoadedRom cached_rom(const std::filesystem::path& path, const FemScene& scene,
                     const RomTrainingOptions& options);

}  // namespace softdrone
