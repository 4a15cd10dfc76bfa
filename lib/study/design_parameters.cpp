#include "study/design_parameters.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "io/input_error.hpp"

namespace softdrone {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
const char* const kSegments[4] = {"metacarpal", "proximal", "medial", "distal"};

// Parses "joints[i].FIELD"; returns i (0..2) or -1.
int joint_index(const std::string& name, std::string& field) {
  if (name.rfind("joints[", 0) != 0 || name.size() < 10 || name[8] != ']' || name[9] != '.') {
    return -1;
  }
  const char c = name[7];
  if (c < '0' || c > '2') return -1;
  field = name.substr(10);
  return c - '0';
}

int segment_index(const std::string& name, const std::string& prefix) {
  if (name.rfind(prefix, 0) != 0) return -1;
  const std::string rest = name.substr(prefix.size());
  for (int i = 0; i < 4; ++i) {
    if (rest == kSegments[i]) return i;
  }
  return -1;
}

double phalanx_sum(const FingerDesign& d) {
  return d.segment_ratios[1] + d.segment_ratios[2] + d.segment_ratios[3];
}
}  // namespace

const std::vector<std::string>& accepted_parameter_names() {
  static const std::vector<std::string> names = {"length_m",
                                                 "width_m",
                                                 "thickness_m",
                                                 "palm_width_m",
                                                 "mount_angle_deg",
                                                 "segment_ratios.metacarpal",
                                                 "segment_ratios.proximal",
                                                 "segment_ratios.medial",
                                                 "segment_ratios.distal",
                                                 "segment_split.proximal",
                                                 "segment_split.distal",
                                                 "joints[i].wedge_angle_deg",
                                                 "joints[i].depth_m",
                                                 "material.youngs_modulus",
                                                 "material.poisson_ratio",
                                                 "material.density"};
  return names;
}

std::string check_parameter_name(const std::string& name) {
  static const StudyDesign probe = [] {
    StudyDesign d;
    d.finger.segment_ratios = {3.5, 2.5, 1.5, 1.0};
    return d;
  }();
  try {
    (void)parameter_value(probe, name);
    return "";
  } catch (const std::invalid_argument&) {
    std::ostringstream msg;
    msg << "unknown parameter \"" << name << "\"; accepted:";
    for (const auto& n : accepted_parameter_names()) msg << ' ' << n;
    msg << " (i = 0, 1, 2)";
    return msg.str();
  }
}

double parameter_value(const StudyDesign& design, const std::string& name) {
  const FingerDesign& d = design.finger;
  if (name == "length_m") return d.length;
  if (name == "width_m") return d.width;
  if (name == "thickness_m") return d.thickness;
  if (name == "palm_width_m") return d.palm_width;
  if (name == "mount_angle_deg") return d.mount_angle / kDeg;
  if (const int i = segment_index(name, "segment_ratios."); i >= 0) {
    return d.segment_ratios[static_cast<std::size_t>(i)];
  }
  if (name == "segment_split.proximal") return d.segment_ratios[1] / phalanx_sum(d);
  if (name == "segment_split.distal") return d.segment_ratios[3] / phalanx_sum(d);
  std::string field;
  if (const int j = joint_index(name, field); j >= 0) {
    const auto& cut = d.joints[static_cast<std::size_t>(j)];
    if (field == "wedge_angle_deg") return cut.wedge_angle / kDeg;
    if (field == "depth_m") return cut.depth;
  }
  if (name == "material.youngs_modulus") return design.material.youngs_modulus;
  if (name == "material.poisson_ratio") return design.material.poisson_ratio;
  if (name == "material.density") return design.material.density;
  throw std::invalid_argument(name);
}

StudyDesign apply_parameters(const StudyDesign& base, const std::vector<std::string>& names,
                             const std::vector<double>& values) {
  if (names.size() != values.size()) {
    throw std::invalid_argument("apply_parameters: names and values differ in size");
  }
  StudyDesign out = base;
  FingerDesign& d = out.finger;
  const std::filesystem::path& file = base.finger.source;
  bool moved = false;  // a length, ratio or the palm changed: the joints follow the ratios
  // Splits are applied after raw ratios so that "segment_ratios.*" and "segment_split.*"
  // combine predictably: the split divides the phalanges' (possibly overridden) ratio sum.
  double split_proximal = -1.0, split_distal = -1.0;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string& name = names[k];
    const double v = values[k];
    auto positive = [&](double value) {
      if (!(value > 0.0) || !std::isfinite(value)) {
        throw InputError(file, name, "must be positive, got " + std::to_string(value));
      }
      return value;
    };
    std::string field;
    if (name == "length_m") {
      d.length = positive(v), moved = true;
    } else if (name == "width_m") {
      d.width = positive(v);
    } else if (name == "thickness_m") {
      d.thickness = positive(v);
    } else if (name == "palm_width_m") {
      d.palm_width = positive(v), moved = true;
    } else if (name == "mount_angle_deg") {
      if (!(v > 0.0 && v < 90.0)) throw InputError(file, name, "must lie in (0, 90)");
      d.mount_angle = v * kDeg;
    } else if (const int i = segment_index(name, "segment_ratios."); i >= 0) {
      d.segment_ratios[static_cast<std::size_t>(i)] = positive(v), moved = true;
    } else if (name == "segment_split.proximal") {
      split_proximal = v, moved = true;
    } else if (name == "segment_split.distal") {
      split_distal = v, moved = true;
    } else if (const int j = joint_index(name, field); j >= 0 && field == "wedge_angle_deg") {
      if (!(v > 0.0 && v < 180.0)) throw InputError(file, name, "must lie in (0, 180)");
      d.joints[static_cast<std::size_t>(j)].wedge_angle = v * kDeg;
    } else if (j >= 0 && field == "depth_m") {
      d.joints[static_cast<std::size_t>(j)].depth = positive(v);
    } else if (name == "material.youngs_modulus") {
      out.material.youngs_modulus = positive(v);
    } else if (name == "material.poisson_ratio") {
      if (!(v > -1.0 && v < 0.5)) throw InputError(file, name, "must lie in (-1, 0.5)");
      out.material.poisson_ratio = v;
    } else if (name == "material.density") {
      out.material.density = positive(v);
    } else {
      throw InputError(file, name, check_parameter_name(name));
    }
  }
  if (split_proximal >= 0.0 || split_distal >= 0.0) {
    const double sum = phalanx_sum(d);
    const double p = split_proximal >= 0.0 ? split_proximal : d.segment_ratios[1] / sum;
    const double q = split_distal >= 0.0 ? split_distal : d.segment_ratios[3] / sum;
    if (!(p > 0.0) || !(q > 0.0) || !(p + q < 1.0)) {
      std::ostringstream msg;
      msg << "proximal (" << p << ") and distal (" << q
          << ") fractions of the phalanges must be positive and leave a medial segment "
             "(sum below 1)";
      throw InputError(file, "segment_split", msg.str());
    }
    d.segment_ratios[1] = p * sum;
    d.segment_ratios[2] = (1.0 - p - q) * sum;
    d.segment_ratios[3] = q * sum;
  }
  if (moved) {
    const auto s = d.ratio_segment_lengths();
    d.joints[0].position = s[0];
    d.joints[1].position = s[0] + s[1];
    d.joints[2].position = s[0] + s[1] + s[2];
  }
  validate_finger_design(d, file);
  return out;
}

}  // namespace softdrone
