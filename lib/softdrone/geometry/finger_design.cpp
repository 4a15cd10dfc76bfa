#include "softdrone/geometry/finger_design.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "softdrone/geometry/design_parameter_registry.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/json_reader.hpp"

namespace softdrone {
namespace {

std::string mm(double metres) {
  std::ostringstream out;
  out << metres * 1000.0 << " mm";
  return out.str();
}
}  // namespace

double JointCutout::half_width() const {
  return depth * std::tan(0.5 * wedge_angle);
}

double FingerDesign::metacarpal_length() const {
  return 0.5 * palm_width + segment_lengths()[0];
}

std::array<double, 4> segment_lengths_from_ratios(double length, double palm_width,
                                                  const std::array<double, 4>& ratios) {
  double sum = 0.0;
  for (double r : ratios) sum += r;
  const double unit = (length + 0.5 * palm_width) / sum;
  return {unit * ratios[0] - 0.5 * palm_width, unit * ratios[1], unit * ratios[2],
          unit * ratios[3]};
}

std::array<double, 4> FingerDesign::ratio_segment_lengths() const {
  return segment_lengths_from_ratios(length, palm_width, segment_ratios);
}

std::array<double, 3> FingerDesign::ratio_joint_positions() const {
  const auto s = ratio_segment_lengths();
  return {s[0], s[0] + s[1], s[0] + s[1] + s[2]};
}

double CutoutInequality::value(const std::array<double, 4>& s, const std::array<double, 3>& h,
                               double tip_inset_m) const {
  double g = tip_inset * tip_inset_m;
  for (std::size_t k = 0; k < 4; ++k) g += segment[k] * s[k];
  for (std::size_t i = 0; i < 3; ++i) g += half_width[i] * h[i];
  return g;
}

const std::vector<CutoutInequality>& cutout_inequalities() {
  static const std::vector<CutoutInequality> list = [] {
    using Kind = CutoutInequality::Kind;
    std::vector<CutoutInequality> out;
    for (int i = 0; i < 3; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const std::string joint = "joints[" + std::to_string(i) + "]";
      for (int side = 0; side < 2; ++side) {  // h_i < s_i (before), h_i < s_i+1 (after)
        CutoutInequality c{Kind::inside_segment, i, "", {}, {}, 0.0};
        c.name = joint + " cutout fits the segment " + (side == 0 ? "before" : "after") + " it";
        c.half_width[ui] = 1.0;
        c.segment[ui + static_cast<std::size_t>(side)] = -1.0;
        out.push_back(c);
      }
    }
    for (int i = 1; i < 3; ++i) {  // h_i-1 + h_i < s_i
      const auto ui = static_cast<std::size_t>(i);
      CutoutInequality c{Kind::no_overlap, i, "", {}, {}, 0.0};
      c.name = "joints[" + std::to_string(i) + "] cutout does not overlap joints[" +
               std::to_string(i - 1) + "]";
      c.half_width[ui - 1] = c.half_width[ui] = 1.0;
      c.segment[ui] = -1.0;
      out.push_back(c);
    }
    CutoutInequality tip{
        Kind::tip_attachment, 2,  "tendon attachment beyond the last cutout", {0.0, 0.0, 0.0, -1.0},
        {0.0, 0.0, 1.0},      1.0};
    out.push_back(tip);  // h_2 + tip_inset < s_3
    return out;
  }();
  return list;
}

std::array<double, 4> FingerDesign::segment_lengths() const {
  return {joints[0].position, joints[1].position - joints[0].position,
          joints[2].position - joints[1].position, length - joints[2].position};
}

double FingerDesign::volume() const {
  double removed = 0.0;
  for (const auto& j : joints) removed += j.depth * j.half_width();  // triangle area d^2 tan(a/2)
  return width * (length * thickness - removed);
}

Eigen::Vector3d FingerDesign::fingertip_point() const {
  return {length, 0.0, 0.5 * thickness};
}

std::vector<TendonPath> FingerDesign::tendon_paths() const {
  std::vector<TendonPath> paths;
  const double y = 0.5 * width - tendons.lateral_offset;
  for (TendonSide side : {TendonSide::flexor, TendonSide::extensor}) {
    const double z =
        side == TendonSide::flexor ? tendons.flexor_offset : thickness - tendons.extensor_offset;
    for (int lateral = 0; lateral < 2; ++lateral) {
      const double yl = lateral == 0 ? -y : y;
      paths.push_back({side, lateral, {length - tendons.tip_inset, yl, z}, {0.0, yl, z}});
    }
  }
  return paths;
}

bool FingerDesign::contains(const Eigen::Vector3d& p, double tolerance) const {
  if (p.x() < -tolerance || p.x() > length + tolerance) return false;
  if (std::abs(p.y()) > 0.5 * width + tolerance) return false;
  if (p.z() < -tolerance || p.z() > thickness + tolerance) return false;
  for (const auto& j : joints) {
    // Inside the open wedge: above the apex towards the palm face, within the V.
    const double half = (j.depth - p.z()) * std::tan(0.5 * j.wedge_angle);
    if (p.z() < j.depth - tolerance && std::abs(p.x() - j.position) < half - tolerance) {
      return false;
    }
  }
  return true;
}

std::vector<Eigen::Isometry3d> FingerDesign::finger_placements() const {
  std::vector<Eigen::Isometry3d> placements;
  const double c = std::cos(mount_angle), s = std::sin(mount_angle);
  Eigen::Matrix3d axes;
  axes.col(0) = Eigen::Vector3d(c, 0.0, -s);  // along the finger: outwards and down
  axes.col(2) = Eigen::Vector3d(s, 0.0, c);   // from the palm-side face to the back
  axes.col(1) = axes.col(2).cross(axes.col(0));
  const Eigen::Vector3d mount_face_centre(0.0, 0.0, 0.5 * thickness);
  for (int f = 0; f < finger_count; ++f) {
    // Fingers 0, 1 on the +x edge; fingers 2, 3 are the same turned half a turn about z,
    // so that finger 2 faces finger 0 and finger 3 faces finger 1.
    const double y = (f % 2 == 0) ? -finger_edge_offset : finger_edge_offset;
    Eigen::Isometry3d on_edge = Eigen::Isometry3d::Identity();
    on_edge.linear() = axes;
    // The centre of the mounting face sits on the palm edge.
    on_edge.translation() =
        Eigen::Vector3d(0.5 * palm_width, f < 2 ? y : -y, 0.0) - axes * mount_face_centre;
    Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
    if (f >= 2)
      turn.linear() =
          Eigen::Matrix3d(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()));
    placements.push_back(turn * on_edge);
  }
  return placements;
}

void validate_finger_design(const FingerDesign& d, const std::filesystem::path& file) {
  auto fail = [&](const std::string& field, const std::string& message) {
    throw InputError(file, field, message);
  };
  const auto ratio = d.ratio_segment_lengths();
  if (ratio[0] <= 0.0) {
    const double sum =
        d.segment_ratios[0] + d.segment_ratios[1] + d.segment_ratios[2] + d.segment_ratios[3];
    const double min_ratio = 0.5 * d.palm_width * sum / (d.length + 0.5 * d.palm_width);
    std::ostringstream msg;
    msg << "the metacarpal (measured from the middle of the palm) must be longer than half the "
           "palm; with these ratios the metacarpal ratio must exceed "
        << min_ratio;
    fail("segment_ratios.metacarpal", msg.str());
  }
  // Each cutout alone: its half-opening must stay short of the neighbouring joint centres (or
  // the base and the tip), i.e. inside the two segments it is cut into.
  const auto s = d.segment_lengths();
  const std::array<double, 3> h = {d.joints[0].half_width(), d.joints[1].half_width(),
                                   d.joints[2].half_width()};
  using Kind = CutoutInequality::Kind;
  for (int i = 0; i < 3; ++i) {
    const auto& j = d.joints[static_cast<std::size_t>(i)];
    const std::string field = "joints[" + std::to_string(i) + "]";
    if (!(j.depth > 0.0 && j.depth < d.thickness)) {
      fail(field + ".depth_m",
           "cutout depth " + mm(j.depth) + " must lie in (0, thickness = " + mm(d.thickness) + ")");
    }
    if (!(j.position > 0.0 && j.position < d.length)) {
      fail(field + ".position_m", "joint position " + mm(j.position) +
                                      " must lie inside the finger (0, " + mm(d.length) + ")");
    }
    const double before = i == 0 ? 0.0 : d.joints[static_cast<std::size_t>(i - 1)].position;
    const double after = i == 2 ? d.length : d.joints[static_cast<std::size_t>(i + 1)].position;
    if (j.position <= before || after <= j.position) {
      fail(field + ".position_m", "joint positions must increase from the base to the tip");
    }
    for (const auto& c : cutout_inequalities()) {
      if (c.kind != Kind::inside_segment || c.joint != i || c.value(s, h, 0.0) < 0.0) continue;
      const auto ui = static_cast<std::size_t>(i);
      fail(field, "cutout is wider (" + mm(2.0 * h[ui]) + " at the palm face) than its segment " +
                      "allows (" + mm(2.0 * std::min(s[ui], s[ui + 1])) +
                      "); reduce wedge_angle_deg or depth_m");
    }
  }
  // Neighbouring cutouts must not overlap.
  for (const auto& c : cutout_inequalities()) {
    if (c.kind != Kind::no_overlap || c.value(s, h, 0.0) < 0.0) continue;
    fail("joints[" + std::to_string(c.joint) + "]",
         "cutout overlaps the cutout of joints[" + std::to_string(c.joint - 1) + "]");
  }

  const auto& t = d.tendons;
  if (!(t.flexor_offset > 0.0 && t.flexor_offset < d.thickness)) {
    fail("tendons.flexor_offset_m", "tendon offset " + mm(t.flexor_offset) +
                                        " is outside the body; allowed (0, " + mm(d.thickness) +
                                        ")");
  }
  if (!(t.extensor_offset > 0.0 && t.extensor_offset < d.thickness)) {
    fail("tendons.extensor_offset_m", "tendon offset " + mm(t.extensor_offset) +
                                          " is outside the body; allowed (0, " + mm(d.thickness) +
                                          ")");
  }
  if (t.flexor_offset + t.extensor_offset >= d.thickness) {
    fail("tendons.extensor_offset_m",
         "flexor and extensor tendons cross: flexor_offset_m + extensor_offset_m must be below the "
         "thickness " +
             mm(d.thickness));
  }
  if (!(t.lateral_offset > 0.0 && t.lateral_offset < 0.5 * d.width)) {
    fail("tendons.lateral_offset_m", "tendon offset " + mm(t.lateral_offset) +
                                         " is outside the body; allowed (0, " + mm(0.5 * d.width) +
                                         ")");
  }
  const auto& tip = cutout_inequalities().back();
  if (!(t.tip_inset > 0.0 && tip.value(s, h, t.tip_inset) < 0.0)) {
    const double distal_free = s[3] - h[2];
    fail("tendons.tip_inset_m",
         "attachment must lie on the distal segment beyond the last cutout; "
         "allowed (0, " +
             mm(distal_free) + ")");
  }
  if (!(t.rest_length_min < t.rest_length_max)) {
    fail("tendons.rest_length_max_m", "must exceed rest_length_min_m");
  }
  if (d.finger_count == 4 &&
      !(d.finger_edge_offset >= 0.5 * d.width &&
        d.finger_edge_offset + 0.5 * d.width <= 0.5 * d.palm_width + 1e-12)) {
    fail("placement.edge_offset_m",
         "two fingers per palm edge must not overlap and must stay on the "
         "palm; allowed [" +
             mm(0.5 * d.width) + ", " + mm(0.5 * d.palm_width - 0.5 * d.width) + "]");
  }
}

FingerDesign load_finger_design(const std::filesystem::path& path) {
  JsonReader root = JsonReader::from_file(path);
  StudyDesign design;  // the registry reads and writes a StudyDesign; the material stays default
  FingerDesign& d = design.finger;
  d.source = path;
  d.name = root.string_or("name", path.stem().string());
  (void)root.string_or("description", "");

  // The registry's parameters, section by section in file order; each section is then
  // finished (its unknown keys are errors).
  for (const char* name : {"finger", "palm", "segment_ratios"}) {
    JsonReader section = root.object(name);
    read_file_parameters(section, std::string("/") + name, design);
    section.finish();
  }
  auto joints = root.objects("joints");
  if (joints.size() != 3) {
    root.fail("joints",
              "expected exactly 3 joints (metacarpal-proximal, proximal-medial, "
              "medial-distal), got " +
                  std::to_string(joints.size()));
  }
  const auto boundaries = d.ratio_joint_positions();
  for (std::size_t i = 0; i < 3; ++i) {
    read_file_parameters(joints[i], "/joints/" + std::to_string(i), design);
    d.joints[i].position =
        joints[i].number_or("position_m", boundaries[i], Range::open(0.0, d.length));
    joints[i].finish();
  }

  JsonReader tendons = root.object("tendons");
  d.tendons.flexor_offset = tendons.number("flexor_offset_m", Range::positive());
  d.tendons.extensor_offset = tendons.number("extensor_offset_m", Range::positive());
  d.tendons.lateral_offset = tendons.number("lateral_offset_m", Range::positive());
  d.tendons.tip_inset = tendons.number("tip_inset_m", Range::positive());
  d.tendons.rest_length_min = tendons.number("rest_length_min_m", Range::positive());
  d.tendons.rest_length_max = tendons.number("rest_length_max_m", Range::positive());
  tendons.finish();

  JsonReader placement = root.object("placement");
  d.finger_count = placement.integer_or("finger_count", 4, 2, 4);
  if (d.finger_count != 2 && d.finger_count != 4) {
    placement.fail("finger_count", "allowed values are 2 (one facing pair) or 4 (two pairs)");
  }
  d.finger_edge_offset = placement.number_or("edge_offset_m", d.finger_count == 2 ? 0.0 : 0.035,
                                             Range::non_negative());
  placement.finish();
  root.finish();

  validate_finger_design(d, path);
  return d;
}

}  // namespace softdrone
