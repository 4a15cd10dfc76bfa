#pragma once
// What a reduced answer reports (`solve --rom`, `ik --rom`, the Python rom= calls; docs/rom.md
// "Certificate"): the ROM file, the full model's certificate (the worst over fingers) and
// whether the loads left the training box.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "softdrone/rom/reduced_model.hpp"
#include "softdrone/rom/reduced_problem.hpp"

namespace softdrone {

// {file, modes, sampled_elements, certificate_residual, certificate_min_volume_ratio,
// extrapolated} of an answer of MODEL (read from FILE).
nlohmann::json rom_answer_report(const std::string& file, const ReducedModel& model,
                                 const std::vector<RomCertificate>& certificates,
                                 bool extrapolated);

}  // namespace softdrone
