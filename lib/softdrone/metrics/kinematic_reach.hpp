#pragma once
// The thesis' 1-DOF kinematic finger model (Sec. 3.2.1, footnote 1, Fig. 3-4): a planar chain
// of the finger's four segments (first = finger part of the metacarpal, proximal, medial,
// distal) whose three joints all rotate at the same relative rate: joint i is at s times its
// range of motion, s in [0, 1]. From it: fingertip reach (base-to-tip distance) against the
// joint-1 angle, the workspace (area swept by the base-to-tip segment), the stop (opposing
// fingertips touching, or the joint limits) and the adaptability indicators of Sec. 3.2.1.
// Every scalar metric has an analytic gradient with respect to the nine KinematicParameter
// coordinates, for gradient-based design optimization (Ipopt).
//
// Reading of the geometry (docs/reach.md):
// - The chain runs along the finger's centre line (z = thickness / 2 in the finger frame of
//   FingerDesign) with the joints at the cutout centres; the base is the centre of the mounting
//   face, which FingerDesign::finger_placements() puts on the palm edge.
// - Finger plane coordinates (u, v): u along the straight finger, v towards its palm side
//   (finger frame -z). Closing is a counter-clockwise rotation in (u, v).
// - Gripper plane (x, z) of finger 0: base at (palm_width / 2, 0), the straight finger points
//   outwards and mount_angle below the palm, (cos m, -sin m); the palm side faces (-sin m, -cos m).
//   The facing finger is the mirror image across x = 0, so the fingers touch when a point of the
//   chain reaches x = contact_clearance (0: centre lines meet).
#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/geometry/ratio_parameters.hpp"

namespace softdrone {

// The coordinates of every gradient in this file.
enum KinematicParameter : int {
  kFirstLength = 0,  // m, finger part of the metacarpal (base to joint 1)
  kProximalLength,   // m, joint 1 to joint 2
  kMedialLength,     // m, joint 2 to joint 3
  kDistalLength,     // m, joint 3 to the tip
  kPalmWidth,        // m
  kMountAngle,       // rad, below the palm plane
  kJoint1Range,      // rad, range of motion (wedge angle)
  kJoint2Range,      // rad
  kJoint3Range,      // rad
  kKinematicParameterCount
};
using KinematicVector = Eigen::Matrix<double, kKinematicParameterCount, 1>;
using KinematicJacobian = Eigen::Matrix<double, Eigen::Dynamic, kKinematicParameterCount>;

// A finger as the kinematic model sees it: plain parameters, no file needed.
struct KinematicFinger {
  std::string name;
  std::array<double, 4> segment_lengths{};  // m: first, proximal, medial, distal
  std::array<double, 3> joint_ranges{};     // rad, in (0, pi)
  double palm_width = 0.0;                  // m
  double mount_angle = 0.0;                 // rad, in (0, pi/2)
  double thickness = 0.0;                   // m, only for drawing outlines (0: lines)

  double length() const;  // m, sum of the segment lengths
  // The nine design parameters in KinematicParameter order, and back.
  KinematicVector parameters() const;
  void set_parameters(const KinematicVector& p);
  // Throws InputError naming CONTEXT (a file or a design name) and the field for lengths <= 0,
  // ranges outside (0, pi), palm width <= 0 or a mount angle outside (0, pi/2).
  void validate(const std::string& context) const;
};

// The kinematic finger of a design file (segment lengths from the joint positions).
KinematicFinger kinematic_finger(const FingerDesign& design);

// A design given by the thesis' parameters: total length, palm width and segment ratios
// metacarpal : proximal : medial : distal with the metacarpal measured from the palm middle
// (Fig. 3-2; segment_lengths_from_ratios of lib/softdrone/geometry).
struct RatioFingerParameters {
  double length = 0.0;                   // m, finger length from the mounting face to the tip
  double palm_width = 0.0;               // m
  double mount_angle = 0.0;              // rad
  std::array<double, 4> ratios{};        // metacarpal, proximal, medial, distal (> 0)
  std::array<double, 3> joint_ranges{};  // rad
};
// The coordinates of the ratio parameterization: RatioParameter of geometry/ratio_parameters.hpp.
using RatioJacobian = Eigen::Matrix<double, kKinematicParameterCount, kRatioParameterCount>;
// Builds the kinematic finger; JACOBIAN (optional) receives d(kinematic parameters) /
// d(ratio parameters), so that a metric gradient g (KinematicVector) becomes g^T J.
KinematicFinger kinematic_finger(const RatioFingerParameters& p, RatioJacobian* jacobian = nullptr);
// The four segment lengths of the ratio parameterization (m) and, if JACOBIAN is given,
// d(kinematic parameters)/d(ratio parameters); no positivity checks (an optimizer evaluates
// its constraints everywhere).
std::array<double, 4> ratio_segment_lengths(const RatioFingerParameters& p,
                                            RatioJacobian* jacobian = nullptr);

struct KinematicReachOptions {
  int samples = 100;  // curve samples, uniform in s over [0, stop], >= 2
  // Stop the motion at this joint-1 angle (rad) if it comes before contact and the limits.
  double joint1_max = std::numeric_limits<double>::infinity();
  double contact_clearance = 0.0;  // m, see the header comment; >= 0
  bool stop_at_contact = true;     // false: run to the joint limits regardless
  int contact_search_steps = 128;  // coarse scan before the contact root is refined, >= 8
  bool gradients = false;          // fill the d_* members of the result

  // True if the options are usable; otherwise writes the reason to ERROR.
  bool is_valid(std::string* error) const;
};

enum class ReachStop { contact, joint_limit, joint1_max };
const char* to_string(ReachStop stop);

struct KinematicReachResult {
  ReachStop stop_reason = ReachStop::joint_limit;
  double stop_s = 1.0;       // relative joint rate at the stop, in [0, 1]
  double stop_joint1 = 0.0;  // rad, joint-1 angle at the stop
  int contact_vertex = -1;   // chain vertex (2 joint 2, 3 joint 3, 4 tip) that touched, or -1

  // Curves, one entry per sample (s uniform over [0, stop_s]).
  std::vector<double> s;
  std::vector<double> joint1;             // rad
  std::vector<double> reach;              // m, base to fingertip
  std::vector<Eigen::Vector2d> tip_path;  // m, fingertip in the gripper (x, z) plane

  double reach_at_stop = 0.0;          // m
  double workspace = 0.0;              // m^2, area swept by the base-to-tip segment
  bool polar_monotone = true;          // the tip's polar angle about the base never turns back
  double longest_rigid_segment = 0.0;  // m, longest of proximal, medial, distal
  double metacarpal_length = 0.0;      // m, palm_width / 2 + first segment (tendon-force proxy)

  // Gradients with respect to the KinematicParameter coordinates (if options.gradients).
  KinematicVector d_stop_joint1 = KinematicVector::Zero();
  KinematicVector d_reach_at_stop = KinematicVector::Zero();
  KinematicVector d_workspace = KinematicVector::Zero();
  KinematicVector d_longest_rigid_segment = KinematicVector::Zero();
  KinematicVector d_metacarpal_length = KinematicVector::Zero();
  KinematicJacobian d_reach;  // samples x 9, d reach[i] / d parameters (with the moving stop)
};

// Evaluates the model. Throws InputError if the finger or the options are invalid.
KinematicReachResult kinematic_reach(const KinematicFinger& finger,
                                     const KinematicReachOptions& options = {});

// --- Building blocks (all at relative rate s; gradients optional) ---

// Fingertip relative to the base in the finger plane (u, v).
Eigen::Vector2d fingertip_offset(const KinematicFinger& finger, double s);
// Reach |fingertip - base| (m); GRADIENT receives d/d parameters at fixed s, D_DS d/ds.
double reach_at(const KinematicFinger& finger, double s, KinematicVector* gradient = nullptr,
                double* d_ds = nullptr);
// The reach at a joint-1 angle (rad): s = angle / joint 1 range (the gradient includes that).
double reach_at_joint1(const KinematicFinger& finger, double joint1_angle,
                       KinematicVector* gradient = nullptr);
// Area (m^2) swept by the base-to-tip segment as s runs over [0, S_END]: the polar integral
// (1/2) int r^2 dphi = (1/2) int (T x T') ds, in closed form (see the .cpp). It equals the
// swept area when the polar angle is monotone (KinematicReachResult::polar_monotone).
double swept_area(const KinematicFinger& finger, double s_end, KinematicVector* gradient = nullptr,
                  double* d_ds = nullptr);
// The five chain vertices (base, joints 1-3, tip) in the gripper (x, z) plane of finger 0.
std::array<Eigen::Vector2d, 5> chain_in_gripper_plane(const KinematicFinger& finger, double s);
// Closed outlines (one per segment, thickness wide) in the gripper plane, for drawing.
std::vector<std::vector<Eigen::Vector2d>> finger_outline(const KinematicFinger& finger, double s);

}  // namespace softdrone
