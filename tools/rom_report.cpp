#include "rom_report.hpp"

#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/rom/rom_report.hpp"

namespace softdrone::cli {

nlohmann::json rom_report_json(const std::string& path, const ReducedModel& model,
                               const std::vector<RomCertificate>& certificates, bool extrapolated) {
  if (extrapolated)
    log_info("warning: the loads leave the reduced model's training box (extrapolated)");
  return rom_answer_report(path, model, certificates, extrapolated);
}

}  // namespace softdrone::cli
