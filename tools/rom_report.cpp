#include "rom_report.hpp"

#include "softdrone/io/log.hpp"

namespace softdrone::cli {

nlohmann::json rom_report_json(const std::string& path,
                               const std::vector<RomCertificate>& certificates, bool extrapolated) {
  if (extrapolated)
    log_info("warning: the loads leave the reduced model's training box (extrapolated)");
  const RomCertificate worst = worst_certificate(certificates);
  return {{"file", path},
          {"certificate_residual", worst.residual},
          {"certificate_min_volume_ratio", worst.min_volume_ratio},
          {"extrapolated", extrapolated}};
}

}  // namespace softdrone::cli
