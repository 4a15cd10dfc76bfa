#pragma once
// A ROM file as Python holds it (softdrone.ReducedModel): read once, shared by the scenes and
// IKs that use it; the rom= arguments take one or a path.
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <variant>
#include <vector>

#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/rom/reduced_model.hpp"
#include "softdrone/rom/reduced_problem.hpp"

namespace softdrone::python {

struct RomHandle {
  std::filesystem::path path;
  std::shared_ptr<const ReducedModel> model;
};

using RomArgument = std::variant<std::shared_ptr<RomHandle>, std::filesystem::path>;

// Reads PATH (ValueError naming it if it is not a ROM file); "auto": the cached model of SCENE's
// finger, trained first if there is none (rom_choice.hpp; progress on stderr).
std::shared_ptr<RomHandle> read_rom(const std::filesystem::path& path,
                                    const FemScene* scene = nullptr);
// The handle of ROM, reading the file if it is a path (SCENE: for "auto").
std::shared_ptr<RomHandle> rom_handle(const RomArgument& rom, const FemScene* scene = nullptr);
// The report of a reduced answer (as `solve --rom --json`'s "rom"); a RuntimeWarning if the
// loads left the training box. With the GIL held.
nlohmann::json rom_report(const RomHandle& rom, const std::vector<RomCertificate>& certificates,
                          bool extrapolated);

}  // namespace softdrone::python
