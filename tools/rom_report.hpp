#pragma once
// What `solve --rom` and `ik --rom` report of a reduced answer: the ROM file and the full
// model's certificate (the worst over fingers), with a warning on stderr when the loads left
// the training box (docs/rom.md "Certificate").
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "softdrone/rom/reduced_problem.hpp"

namespace softdrone::cli {

nlohmann::json rom_report_json(const std::string& path,
                               const std::vector<RomCertificate>& certificates, bool extrapolated);

}  // namespace softdrone::cli
