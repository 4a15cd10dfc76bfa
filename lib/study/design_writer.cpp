#include "study/design_writer.hpp"

#include <cmath>
#include <numbers>

#include "io/atomic_file.hpp"

namespace softdrone {

nlohmann::json design_to_json(const FingerDesign& d, const std::string& description) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  nlohmann::json j;
  j["name"] = d.name;
  if (!description.empty()) j["description"] = description;
  j["finger"] = {{"length_m", d.length}, {"width_m", d.width}, {"thickness_m", d.thickness}};
  j["palm"] = {{"width_m", d.palm_width}, {"mount_angle_deg", d.mount_angle * kDeg}};
  j["segment_ratios"] = {{"metacarpal", d.segment_ratios[0]},
                         {"proximal", d.segment_ratios[1]},
                         {"medial", d.segment_ratios[2]},
                         {"distal", d.segment_ratios[3]}};
  const auto s = d.ratio_segment_lengths();
  const double boundaries[3] = {s[0], s[0] + s[1], s[0] + s[1] + s[2]};
  nlohmann::json joints = nlohmann::json::array();
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& cut = d.joints[i];
    nlohmann::json joint = {{"wedge_angle_deg", cut.wedge_angle * kDeg}, {"depth_m", cut.depth}};
    if (std::abs(cut.position - boundaries[i]) > 1e-12) joint["position_m"] = cut.position;
    joints.push_back(joint);
  }
  j["joints"] = joints;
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
