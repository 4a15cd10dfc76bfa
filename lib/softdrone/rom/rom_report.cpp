#include "softdrone/rom/rom_report.hpp"

namespace softdrone {

nlohmann::json rom_answer_report(const std::string& file, const ReducedModel& model,
                                 const std::vector<RomCertificate>& certificates,
                                 bool extrapolated) {
  const RomCertificate worst = worst_certificate(certificates);
  return {{"file", file},
          {"modes", model.modes()},
          {"sampled_elements", model.sample.elements.size()},
          {"certificate_residual", worst.residual},
          {"certificate_min_volume_ratio", worst.min_volume_ratio},
          {"extrapolated", extrapolated}};
}

}  // namespace softdrone
