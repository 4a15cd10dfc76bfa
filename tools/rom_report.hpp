#pragma once
// What `solve --rom` and `ik --rom` report of a reduced answer (rom_answer_report), with a
// warning on stderr when the loads left the training box (docs/rom.md "Certificate").
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/rom/reduced_model.hpp"
#include "softdrone/rom/reduced_problem.hpp"

namespace softdrone::cli {

// The ROM file a subcommand solves on: none with --full (FULL), else --rom (OPTION), else the
// scene's "rom" key; InputError for --rom with --full.
std::string chosen_rom(const std::string& option, bool full, const FemScene& scene);

nlohmann::json rom_report_json(const std::string& path, const ReducedModel& model,
                               const std::vector<RomCertificate>& certificates, bool extrapolated);

}  // namespace softdrone::cli
