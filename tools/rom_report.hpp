#pragma once
// What `solve --rom` and `ik --rom` report of a reduced answer (rom_answer_report), with a
// warning on stderr when the loads left the training box (docs/rom.md "Certificate").
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/rom/reduced_model.hpp"
#include "softdrone/rom/reduced_problem.hpp"
#include "softdrone/rom/rom_choice.hpp"

namespace softdrone::cli {

nlohmann::json rom_report_json(const std::string& path, const ReducedModel& model,
                               const std::vector<RomCertificate>& certificates, bool extrapolated);

}  // namespace softdrone::cli
