#include "softdrone/geometry/design_writer.hpp"

#include <cmath>

#include "softdrone/geometry/design_parameter_registry.hpp"
#include "softdrone/io/atomic_file.hpp"

namespace softdrone {

nlohmann::json design_to_json(const FingerDesign& d, const std::string& description) {
  nlohmann::json j;
  j["name"] = d.name;
  if (!description.empty()) j["description"] = description;
  write_file_parameters(StudyDesign{d, {}}, j);  // the joints array grows in order: joints/0 first
  const auto boundaries = d.ratio_joint_positions();
  for (std::size_t i = 0; i < 3; ++i) {
    const double position = d.joints[i].position;
    if (std::abs(position - boundaries[i]) > 1e-12) j["joints"][i]["position_m"] = position;
  }
  const auto& t = d.tendons;
  j["tendons"] = {
      {"flexor_offset_m", t.flexor_offset},     {"extensor_offset_m", t.extensor_offset},
      {"lateral_offset_m", t.lateral_offset},   {"tip_inset_m", t.tip_inset},
      {"rest_length_min_m", t.rest_length_min}, {"rest_length_max_m", t.rest_length_max}};
  j["placement"] = {{"finger_count", d.finger_count}, {"edge_offset_m", d.finger_edge_offset}};
  return j;
}

void write_finger_design(const std::filesystem::path& path, const FingerDesign& design,
                         const std::string& description) {
  write_text_atomically(path, design_to_json(design, description).dump(2) + "\n");
}

}  // namespace softdrone
