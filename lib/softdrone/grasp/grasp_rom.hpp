#pragma once
// The reduced model a dynamic grasp runs its soft fingers on (docs/grasping.md "Reduced
// model"): a ROM file, or "auto": trained once for the trial's finger with contact snapshots
// (a grasp presses the fingers against the object, which the actuation snapshots alone do not
// span) and cached beside the default model as <fingerprint>-grasp.h5 (rom_choice.hpp).
#include <functional>
#include <string>

#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/rom/rom_choice.hpp"
#include "softdrone/rom/rom_training.hpp"

namespace softdrone {

// The training "auto" runs for a grasp: 24 samples over the design's winch travel, 40 modes,
// and the static responses to a contact force at 12 surface nodes, that force scaled with the
// material's Young's modulus (2 N at 1 MPa, so every finger's responses are as large as Design
// 2's; docs/grasping.md).
RomTrainingOptions grasp_rom_training_options(const FemScene& scene);

// The model of CHOICE (a ROM file, or "auto" as above) for SCENE's finger; PROGRESS gets one
// line per training stage, CANCEL is polled while training.
LoadedRom load_grasp_rom(const std::string& choice, const FemScene& scene,
                         const std::function<void(const std::string&)>& progress = {},
                         const std::function<bool()>& cancel = {});

}  // namespace softdrone
