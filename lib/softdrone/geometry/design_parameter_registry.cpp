#include "softdrone/geometry/design_parameter_registry.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "softdrone/io/units.hpp"

namespace softdrone {
namespace {
// Bounds of single design values.
const Range kMountAngleDegRange = Range::open(0.0, 90.0);   // palm.mount_angle_deg
const Range kWedgeAngleDegRange = Range::open(0.0, 180.0);  // joints[i].wedge_angle_deg
const char* const kSegments[4] = {"metacarpal", "proximal", "medial", "distal"};

double phalanx_sum(const FingerDesign& d) {
  return d.segment_ratios[1] + d.segment_ratios[2] + d.segment_ratios[3];
}

RatioColumn unit_column(int coordinate, double factor) {
  RatioColumn c = RatioColumn::Zero();
  c[coordinate] = factor;
  return c;
}

// An entry whose value is a plain field of the design, REF(design) (the field is SCALE times the
// value: radians for a value in degrees).
template <class Ref>
DesignParameter field(std::string name, std::string unit, Range range, std::string file_key,
                      Ref ref, double scale = 1.0) {
  DesignParameter p;
  p.name = std::move(name);
  p.unit = std::move(unit);
  p.range = range;
  p.file_key = std::move(file_key);
  p.get = [ref, scale](const StudyDesign& d) { return ref(d) / scale; };
  p.set = [ref, scale](StudyDesign& d, double v) { ref(d) = v * scale; };
  if (!p.file_key.empty()) {
    p.read = [key = nlohmann::json::json_pointer(p.file_key).back(), range](
                 JsonReader& section, const StudyDesign&) { return section.number(key, range); };
  }
  return p;
}

// joints[i].depth_m, or the remaining thickness bridge_m instead (README.md, "Design file").
double read_cutout_depth(JsonReader& joint, const StudyDesign& design) {
  if (joint.has("depth_m") == joint.has("bridge_m")) {
    joint.fail("", "give exactly one of depth_m (cutout depth) or bridge_m (remaining thickness)");
  }
  if (joint.has("depth_m")) return joint.number("depth_m", Range::positive());
  const double thickness = design.finger.thickness;
  return thickness - joint.number("bridge_m", Range::open(0.0, thickness));
}

std::vector<DesignParameter> make_registry() {
  std::vector<DesignParameter> list;
  auto finger = [](double FingerDesign::*member) {
    return [member](auto& d) -> auto& {
      return d.finger.*member;
    };
  };
  list.push_back(
      field("length_m", "m", Range::positive(), "/finger/length_m", finger(&FingerDesign::length)));
  list.back().moves_joints = true;
  list.push_back(
      field("width_m", "m", Range::positive(), "/finger/width_m", finger(&FingerDesign::width)));
  list.push_back(field("thickness_m", "m", Range::positive(), "/finger/thickness_m",
                       finger(&FingerDesign::thickness)));
  list.push_back(field("palm_width_m", "m", Range::positive(), "/palm/width_m",
                       finger(&FingerDesign::palm_width)));
  list.back().moves_joints = true;
  list.back().ratio_derivative = [](const FingerDesign&) {
    return unit_column(kRatioPalmWidth, 1.0);
  };
  list.push_back(field("mount_angle_deg", "deg", kMountAngleDegRange, "/palm/mount_angle_deg",
                       finger(&FingerDesign::mount_angle), kDeg));
  list.back().read = [](JsonReader& palm, const StudyDesign&) {  // 45 degrees unless given
    return palm.number_or("mount_angle_deg", 45.0, kMountAngleDegRange);
  };
  list.back().ratio_derivative = [](const FingerDesign&) {
    return unit_column(kRatioMountAngle, kDeg);
  };
  for (int i = 0; i < 4; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    list.push_back(field(
        std::string("segment_ratios.") + kSegments[i], "1", Range::positive(),
        std::string("/segment_ratios/") + kSegments[i], [ui](auto& d) -> auto& {
          return d.finger.segment_ratios[ui];
        }));
    list.back().kind = DesignParameter::Kind::ratio;
    list.back().moves_joints = true;
    list.back().ratio_derivative = [i](const FingerDesign&) {
      return unit_column(kRatioMetacarpal + i, 1.0);
    };
  }
  // A fraction of the phalanges' ratio sum; the medial segment takes the rest (Sec. 3.2.1).
  for (const int segment : {1, 3}) {
    DesignParameter p;
    p.name = std::string("segment_split.") + kSegments[segment];
    p.unit = "1";
    p.range = Range::open(0.0, 1.0);
    p.kind =
        segment == 1 ? DesignParameter::Kind::split_proximal : DesignParameter::Kind::split_distal;
    p.moves_joints = true;
    const auto us = static_cast<std::size_t>(segment);
    p.get = [us](const StudyDesign& d) {
      return d.finger.segment_ratios[us] / phalanx_sum(d.finger);
    };
    p.ratio_derivative = [segment](const FingerDesign& base) {
      const double sum = phalanx_sum(base);
      return RatioColumn(unit_column(kRatioMetacarpal + segment, sum) +
                         unit_column(kRatioMedial, -sum));
    };
    list.push_back(p);
  }
  for (int i = 0; i < 3; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const std::string name = "joints[" + std::to_string(i) + "].";
    const std::string key = "/joints/" + std::to_string(i) + "/";
    list.push_back(field(
        name + "wedge_angle_deg", "deg", kWedgeAngleDegRange,
        key + "wedge_angle_deg", [ui](auto& d) -> auto& { return d.finger.joints[ui].wedge_angle; },
        kDeg));
    list.back().ratio_derivative = [i](const FingerDesign&) {
      return unit_column(kRatioJoint1Range + i, kDeg);
    };
    list.push_back(field(
        name + "depth_m", "m", Range::positive(),
        key + "depth_m", [ui](auto& d) -> auto& { return d.finger.joints[ui].depth; }));
    list.back().read = read_cutout_depth;
  }
  list.push_back(field(
      "material.youngs_modulus", "Pa", Range::positive(), "",
      [](auto& d) -> auto& { return d.material.youngs_modulus; }));
  list.push_back(field(
      "material.poisson_ratio", "1", Range::open(-1.0, 0.5), "",
      [](auto& d) -> auto& { return d.material.poisson_ratio; }));
  list.push_back(field(
      "material.density", "kg/m^3", Range::positive(), "",
      [](auto& d) -> auto& { return d.material.density; }));
  return list;
}
}  // namespace

const std::vector<DesignParameter>& design_parameters() {
  static const std::vector<DesignParameter> list = make_registry();
  return list;
}

const DesignParameter* find_design_parameter(const std::string& name) {
  for (const auto& p : design_parameters()) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

bool write_parameters(StudyDesign& design, const std::vector<const DesignParameter*>& parameters,
                      const std::vector<double>& values, std::array<double, 2>* split) {
  using Kind = DesignParameter::Kind;
  bool moved = false;
  std::optional<double> proximal, distal;  // requested fractions
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    const DesignParameter& p = *parameters[k];
    moved = moved || p.moves_joints;
    if (p.kind == Kind::split_proximal) {
      proximal = values[k];
    } else if (p.kind == Kind::split_distal) {
      distal = values[k];
    } else {
      p.set(design, values[k]);
    }
  }
  if (split != nullptr) split->fill(std::numeric_limits<double>::quiet_NaN());
  if (!proximal && !distal) return moved;
  // The split divides the phalanges' (possibly overridden) ratio sum.
  auto& r = design.finger.segment_ratios;
  const double sum = phalanx_sum(design.finger);
  const double p = proximal ? *proximal : r[1] / sum;
  const double q = distal ? *distal : r[3] / sum;
  r[1] = p * sum;
  r[2] = (1.0 - p - q) * sum;
  r[3] = q * sum;
  if (split != nullptr) *split = {p, q};
  return moved;
}

void read_file_parameters(JsonReader& section, const std::string& section_pointer,
                          StudyDesign& design) {
  const nlohmann::json::json_pointer here(section_pointer);
  for (const auto& p : design_parameters()) {
    if (p.file_key.empty() || nlohmann::json::json_pointer(p.file_key).parent_pointer() != here) {
      continue;
    }
    p.set(design, p.read(section, design));
  }
}

void write_file_parameters(const StudyDesign& design, nlohmann::json& file) {
  for (const auto& p : design_parameters()) {
    if (!p.file_key.empty()) file[nlohmann::json::json_pointer(p.file_key)] = p.get(design);
  }
}

}  // namespace softdrone
