#pragma once
// Two-part casting mold for one silicone finger (thesis Sec. 3.2.2: Dragon Skin 30 cast around
// nylon tendon tubes; Sec. 3.4: the finger base sits in a 3-sided socket and is screwed in).
//
// Geometry, all in the finger frame (m, see geometry/finger_design.hpp):
//   - parting plane z = 0, the palm-side face. Every line along z meets the finger in one
//     interval [z_palm(x), thickness], and each V cutout widens towards z = 0, so
//       "top"    = outer box above z = 0 minus the finger's bounding box: a rectangular pocket
//                  that lifts off along +z, carrying the pour spout and the vents;
//       "bottom" = the plate below z = 0 plus the wedges that form the cutouts; the wedges
//                  withdraw along -z without undercut and keep the hinge faces in one piece.
//   - conical registration keys on the bottom's side rims enter sockets in the top, enlarged
//     by the clearance along the cone's normals;
//   - straight holes through both end walls (and through the wedges) on each tendon's (y, z)
//     hold the nylon tubes on the designed routing while the silicone cures;
//   - the mounting face x = 0 is the flat, square inner face of the base end wall (it seats in
//     the socket), with the tube exits at the designed positions and a hole for a pilot rod on
//     the finger axis that leaves the screw's pilot hole.
// Rods are withdrawn along x before the mold is opened.
#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/mesh_data/tet_mesh.hpp"

namespace softdrone {

// Dragon Skin 30 (Smooth-On technical bulletin): 1.08 g/cm^3.
inline constexpr double kDragonSkin30Density = 1080.0;  // kg/m^3

struct MoldOptions {
  double wall = 0.008;            // m, wall around the cavity and thickness of the bottom plate
  double clearance = 0.0002;      // m, gap between mating surfaces (keys, tube holes)
  double key_diameter = 0.005;    // m, base diameter of the conical registration keys
  double tube_diameter = 0.002;   // m, outer diameter of the nylon tendon tubes
  double spout_diameter = 0.006;  // m, pour spout diameter where it meets the cavity
  double vent_diameter = 0.002;   // m
  double pilot_diameter = 0.003;  // m, rod forming the mount screw's pilot hole; 0 = none
  int circle_segments = 24;       // sides of the polygons approximating circles
};

// The limits validate_mold_options enforces, for messages and tests.
double minimum_wall(const MoldOptions& options);    // m: socket diameter + 2 x 1 mm rim
inline constexpr double kMaximumWall = 0.05;        // m
inline constexpr double kMaximumClearance = 0.001;  // m

// Throws InputError naming the option (e.g. "--wall") and its allowed range when OPTIONS do not
// fit DESIGN: walls thinner than the keys, negative clearance, tubes outside the finger, ...
void validate_mold_options(const MoldOptions& options, const FingerDesign& design);

// A straight hole from START to END (m), a regular polygon of circle_segments sides whose
// inscribed circle has radius START_RADIUS at START and END_RADIUS at END (so a round rod of
// that radius fits).
struct Channel {
  std::string name;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  double start_radius = 0.0;
  double end_radius = 0.0;
};

// A conical key (frustum) on the bottom part, base on z = 0, pointing +z into a socket in the
// top part. Radii are the inscribed radii of the polygons. The socket is the key's frustum
// offset by the clearance along its side and top normals (a polyhedral offset contains the
// Minkowski sum, so the gap is at least the clearance everywhere).
struct ConicalKey {
  Eigen::Vector3d base_center = Eigen::Vector3d::Zero();
  double base_radius = 0.0;
  double tip_radius = 0.0;
  double height = 0.0;
  double socket_base_radius = 0.0;
  double socket_tip_radius = 0.0;
  double socket_height = 0.0;
};

struct MoldLayout {
  Eigen::AlignedBox3d outer_box;   // the assembled mold
  Eigen::AlignedBox3d finger_box;  // the finger's bounding box [0,L] x [-w/2,w/2] x [0,t]
  double slab_top = 0.0;           // z up to which the bottom part fills the cutouts
  std::vector<ConicalKey> keys;
  std::vector<Channel> tendon_holes;  // one per FingerDesign::tendon_paths(), same order
  Channel spout;
  std::vector<Channel> vents;
  std::optional<Channel> pilot;
};

// The positions and sizes of every feature (no booleans). Call after validate_mold_options.
MoldLayout mold_layout(const FingerDesign& design, const MoldOptions& options);

// Volume (m^3) of round tubes of DIAMETER along each tendon line that lies inside the finger
// (they span the cutouts in the air): the silicone they displace.
double tube_volume_in_finger(const FingerDesign& design, double diameter);

struct SolidCheck {
  bool closed = false;
  bool manifold = false;  // no non-manifold vertices (edges are manifold by construction)
  bool outward_oriented = false;
  bool self_intersection_free = false;
  double volume = 0.0;  // m^3
  bool ok() const { return closed && manifold && outward_oriented && self_intersection_free; }
  std::string failures() const;  // "closed, outward oriented" ...: what failed
};

struct MoldPart {
  std::string name;   // "top", "bottom"
  TriMesh assembled;  // finger frame (m)
  // From the finger frame to the print bed frame (m): the largest flat outer face on z = 0,
  // the part's bounding box starting at x = y = 0.
  Eigen::Isometry3d print_transform = Eigen::Isometry3d::Identity();
  TriMesh print;                 // millimetres, rounded to float32 exactly as written to STL
  SolidCheck check;              // of PRINT, the mesh that is written
  double print_face_area = 0.0;  // m^2, the face on the bed
};

struct Mold {
  FingerDesign design;
  MoldOptions options;
  MoldLayout layout;
  TriMesh finger;  // the cavity (finger_surface)
  std::vector<MoldPart> parts;
  double cavity_volume = 0.0;    // m^3, enclosed by the finger surface
  double tube_volume = 0.0;      // m^3, displaced by the tubes inside the finger
  double silicone_volume = 0.0;  // m^3, cavity minus tubes
  double silicone_mass = 0.0;    // kg
  // Sum of the part volumes minus the volume of their union (m^3): 0 when they do not overlap.
  double part_overlap_volume = 0.0;
  // The same for the parts and the finger together.
  double finger_overlap_volume = 0.0;
  bool valid = false;
  std::string status;  // "ok" or what failed
  double seconds = 0.0;
};

// Builds the mold by corefinement (CGAL, exact constructions) and checks every part: closed,
// manifold, outward oriented, free of self-intersections, no overlap. Validates OPTIONS first
// (InputError). A part that fails a check leaves valid = false and says why in status.
Mold make_mold(const FingerDesign& design, const MoldOptions& options);

// Writes DIR/mold_<part>.stl (binary, mm, laid flat) for every part that passed its checks,
// DIR/assembly.vtu (parts and finger in the finger frame, m, cell data "part") and
// DIR/mold.json (the returned report). Each file is written atomically.
nlohmann::json write_mold(const Mold& mold, const std::filesystem::path& dir);

// The JSON report (see docs/mold.md) without writing anything; FILES are the part file names.
nlohmann::json mold_report(const Mold& mold);

}  // namespace softdrone
