#pragma once
// A parametric soft finger and its placement on the palm (thesis Sec. 3.2.1, Figs. 3-2, 3-3).
//
// Finger frame (m): x runs along the finger from its base (x = 0, the mounting face) to the
// tip (x = length); y across the width, centred (|y| <= width/2); z through the thickness,
// from the palm-side face (z = 0, where the joint cutouts are and the finger closes towards)
// to the back (z = thickness).
//
// Gripper (body) frame: origin at the centre of the palm, z up towards the quadrotor, the
// palm in the plane z = 0. Fingers are mounted on the two palm edges x = +-palm_width/2, in
// pairs facing each other, pointing outwards and down at the mount angle below the palm.
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "softdrone/io/json_reader.hpp"

namespace softdrone {

// The segment lengths the ratios imply (thesis Fig. 3-2): the chain from the palm middle to the
// tip, palm/2 + length, is split by the ratios, unit = (length + palm/2) / sum(ratios), and the
// first segment is the metacarpal's share minus half the palm. No positivity checks.
std::array<double, 4> segment_lengths_from_ratios(double length, double palm_width,
                                                  const std::array<double, 4>& ratios);

// A wedge (V-shaped) cutout across the full width on the palm side. Its apex lies at
// depth below the palm-side face, centred at position along the finger; the wedge angle is
// the joint's range of motion before the cut faces close.
struct JointCutout {
  double position = 0.0;     // m from the finger base to the cutout centre
  double wedge_angle = 0.0;  // rad, in (0, pi)
  double depth = 0.0;        // m, in (0, thickness)

  double half_width() const;  // m, half the opening at the palm-side face
};

// Tendon routing: two tendon pairs per finger on opposite faces (thesis Fig. 2-1, Sec. 3.1).
// Each tendon runs straight along x at a fixed (y, z), from the attachment point near the
// fingertip to its exit at the base; across a cutout it spans the gap in a straight line.
struct TendonRouting {
  double flexor_offset = 0.0;    // m, from the palm-side face (z = flexor_offset)
  double extensor_offset = 0.0;  // m, from the back face (z = thickness - extensor_offset)
  double lateral_offset = 0.0;   // m, from the side faces (y = +-(width/2 - lateral_offset))
  double tip_inset = 0.0;        // m, attachment point distance from the tip face
  double rest_length_min = 0.0;  // m, winch travel: the shortest commandable rest length
  double rest_length_max = 0.0;  // m, the longest
};

enum class TendonSide { flexor, extensor };

// One tendon of one finger in the finger frame: from the fingertip attachment to the base exit.
struct TendonPath {
  TendonSide side = TendonSide::flexor;
  int lateral = 0;             // 0 for y < 0, 1 for y > 0
  Eigen::Vector3d attachment;  // near the tip
  Eigen::Vector3d exit;        // on the base face x = 0
};

struct FingerDesign {
  std::string name;
  std::filesystem::path source;  // the design file it was read from (empty if built in code)

  double length = 0.0;       // m, finger length from the mounting face to the tip
  double width = 0.0;        // m
  double thickness = 0.0;    // m
  double palm_width = 0.0;   // m
  double mount_angle = 0.0;  // rad, below the palm plane, pointing outwards
  // metacarpal : proximal : medial : distal; the metacarpal is measured from the middle of the
  // palm, so its finger part is metacarpal_length() - palm_width / 2 (thesis Fig. 3-2).
  std::array<double, 4> segment_ratios{};
  std::array<JointCutout, 3> joints{};
  TendonRouting tendons;
  int finger_count = 4;
  double finger_edge_offset = 0.0;  // m, |y| of each finger's centre on its palm edge

  // The composite metacarpal length, half palm plus the first finger segment (m).
  double metacarpal_length() const;
  // Lengths along the finger of its four segments between the base, the three joint centres
  // and the tip: first (metacarpal part), proximal, medial, distal (m). They sum to length.
  std::array<double, 4> segment_lengths() const;
  // The segment lengths implied by the ratios alone (joint centres at segment boundaries).
  std::array<double, 4> ratio_segment_lengths() const;
  // The joint centres at those boundaries (m from the base): where a design file's joints sit
  // unless it gives position_m, and where studies move them when the ratios change.
  std::array<double, 3> ratio_joint_positions() const;

  // Volume of the solid finger with its cutouts (m^3), in closed form.
  double volume() const;
  // The fingertip reference point in the finger frame: the centre of the tip face.
  Eigen::Vector3d fingertip_point() const;
  // The four tendons of one finger: flexors (y < 0, y > 0), then extensors (y < 0, y > 0).
  std::vector<TendonPath> tendon_paths() const;
  // True if the point (finger frame) is inside the solid (cutouts removed); boundary counts.
  bool contains(const Eigen::Vector3d& p, double tolerance = 0.0) const;

  // Rigid transforms from each finger's frame to the gripper frame, finger_count of them:
  // fingers 0, 1 on the +x edge (y < 0, y > 0), fingers 2, 3 on the -x edge facing them.
  std::vector<Eigen::Isometry3d> finger_placements() const;
};

// One cutout inequality of validate_finger_design, linear in the four segment lengths s (joint
// centre to joint centre, FingerDesign::segment_lengths) and the three cutout half-openings h at
// the palm face: g = segment . s + half_width . h + tip_inset * tendons.tip_inset, buildable iff
// g < 0. The design optimizer imposes the same inequalities with a margin (g + margin <= 0).
struct CutoutInequality {
  enum class Kind { inside_segment, no_overlap, tip_attachment };
  Kind kind = Kind::inside_segment;
  int joint = 0;     // the cutout the inequality is reported on (joints[joint])
  std::string name;  // for the optimizer's constraint names
  std::array<double, 4> segment{};
  std::array<double, 3> half_width{};
  double tip_inset = 0.0;

  double value(const std::array<double, 4>& s, const std::array<double, 3>& h,
               double tip_inset_m) const;
};
// Each cutout inside the two segments it is cut into (before, after), neighbouring cutouts not
// overlapping, and the tendon attachment on the distal segment beyond the last cutout.
const std::vector<CutoutInequality>& cutout_inequalities();

// Reads and validates a design file (README.md, "Design file"); the values that are design
// parameters are read through their registry entries (design_parameter_registry.hpp). Throws
// InputError naming the file, field and allowed range for any invalid value, unknown key or
// wrong type.
FingerDesign load_finger_design(const std::filesystem::path& path);

// Checks the cross-field constraints (cutouts inside their segments and not overlapping,
// tendons inside the body, ...). Throws InputError naming FILE and the field.
void validate_finger_design(const FingerDesign& design, const std::filesystem::path& file);

}  // namespace softdrone
