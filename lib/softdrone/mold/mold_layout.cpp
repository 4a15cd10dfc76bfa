// Feature layout and option checks of the casting mold (no booleans here; see cgal_mold.cpp).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "softdrone/io/input_error.hpp"
#include "softdrone/mold/mold.hpp"

namespace softdrone {
namespace {

constexpr double kRim = 0.001;           // m, material left on each side of a key socket
constexpr double kOvershoot = 0.001;     // m, cutters reach this far past the faces they cut
constexpr double kKeyHeightRatio = 0.8;  // key height / base diameter
constexpr double kKeyTipRatio = 0.5;     // tip radius / base radius

std::string mm(double metres) {
  std::ostringstream out;
  out << metres * 1000.0 << " mm";
  return out.str();
}

[[noreturn]] void fail(const std::string& option, const std::string& message) {
  throw InputError("", option, message);
}

// Socket radii for a key: the frustum's side moved out by CLEARANCE along its normal, which
// moves the inscribed radius by clearance / cos(beta), beta the side's angle from the axis.
ConicalKey make_key(const Eigen::Vector3d& base, double diameter, double clearance) {
  ConicalKey key;
  key.base_center = base;
  key.base_radius = 0.5 * diameter;
  key.tip_radius = kKeyTipRatio * key.base_radius;
  key.height = kKeyHeightRatio * diameter;
  const double tan_beta = (key.base_radius - key.tip_radius) / key.height;
  const double radial = clearance * std::sqrt(1.0 + tan_beta * tan_beta);
  key.socket_height = key.height + clearance;
  key.socket_base_radius = key.base_radius + radial;
  key.socket_tip_radius = key.tip_radius + radial - clearance * tan_beta;
  return key;
}

}  // namespace

std::string SolidCheck::failures() const {
  std::vector<std::string> failed;
  if (!closed) failed.emplace_back("not closed");
  if (!manifold) failed.emplace_back("not manifold");
  if (!outward_oriented) failed.emplace_back("not outward oriented");
  if (!self_intersection_free) failed.emplace_back("self-intersecting");
  std::string out;
  for (const auto& f : failed) out += (out.empty() ? "" : ", ") + f;
  return out;
}

double minimum_wall(const MoldOptions& o) {
  return 2.0 * make_key(Eigen::Vector3d::Zero(), o.key_diameter, o.clearance).socket_base_radius +
         2.0 * kRim;
}

void validate_mold_options(const MoldOptions& o, const FingerDesign& d) {
  if (!(o.clearance >= 0.0 && o.clearance <= kMaximumClearance)) {
    fail("--clearance", "clearance " + mm(o.clearance) + " is outside the allowed range [0, " +
                            mm(kMaximumClearance) + "]");
  }
  if (!(o.key_diameter >= 0.002 && o.key_diameter <= 0.02)) {
    fail("--key-diameter",
         "key diameter " + mm(o.key_diameter) + " is outside the allowed range [2 mm, 20 mm]");
  }
  const double min_wall = minimum_wall(o);
  if (!(o.wall >= min_wall && o.wall <= kMaximumWall)) {
    fail("--wall", "wall " + mm(o.wall) +
                       (o.wall < min_wall
                            ? " is thinner than the registration keys need (" + mm(o.key_diameter) +
                                  " keys, sockets with clearance plus a 1 mm rim each side)"
                            : " is too thick") +
                       "; allowed [" + mm(min_wall) + ", " + mm(kMaximumWall) + "]");
  }
  if (o.circle_segments < 8 || o.circle_segments > 128) {
    fail("circle_segments", "allowed [8, 128], got " + std::to_string(o.circle_segments));
  }
  // The tubes must lie inside the finger and apart from each other.
  const auto& t = d.tendons;
  const double lateral_gap = d.width - 2.0 * t.lateral_offset;
  const double vertical_gap = d.thickness - t.flexor_offset - t.extensor_offset;
  const double tube_max = 2.0 * std::min({t.flexor_offset, t.extensor_offset, t.lateral_offset,
                                          0.5 * lateral_gap, 0.5 * vertical_gap});
  const double hole = o.tube_diameter + o.clearance;
  if (!(o.tube_diameter > 0.0 && hole < tube_max)) {
    fail("--tube-diameter",
         "tube diameter " + mm(o.tube_diameter) +
             " (plus the clearance) does not fit the designed routing inside the "
             "finger; allowed (0, " +
             mm(tube_max - o.clearance) + ")");
  }
  const double spout_max = d.width - 0.002;
  if (!(o.spout_diameter >= 0.002 && o.spout_diameter <= spout_max)) {
    fail("--spout-diameter", "spout diameter " + mm(o.spout_diameter) +
                                 " must fit on the finger's back face; allowed [2 mm, " +
                                 mm(spout_max) + "]");
  }
  if (!(o.vent_diameter >= 0.0005 && o.vent_diameter <= spout_max)) {
    fail("--vent-diameter",
         "vent diameter " + mm(o.vent_diameter) + " allowed [0.5 mm, " + mm(spout_max) + "]");
  }
  if (o.pilot_diameter != 0.0) {
    // The pilot rod sits on the finger axis (y = 0, z = thickness/2) and must clear the tubes.
    double clear = 0.5 * d.thickness;
    for (const auto& path : d.tendon_paths()) {
      clear = std::min(
          clear, std::hypot(path.exit.y(), path.exit.z() - 0.5 * d.thickness) - 0.5 * hole - kRim);
    }
    const double pilot_max = 2.0 * clear - o.clearance;
    if (!(o.pilot_diameter > 0.0 && o.pilot_diameter <= pilot_max)) {
      fail("--pilot-diameter", "pilot rod diameter " + mm(o.pilot_diameter) +
                                   " must clear the tendon tubes on the mounting face; allowed 0 "
                                   "(none) or (0, " +
                                   mm(std::max(0.0, pilot_max)) + "]");
    }
  }
}

MoldLayout mold_layout(const FingerDesign& d, const MoldOptions& o) {
  MoldLayout layout;
  const double hw = 0.5 * d.width, w = o.wall;
  layout.finger_box = Eigen::AlignedBox3d(Eigen::Vector3d(0.0, -hw, 0.0),
                                          Eigen::Vector3d(d.length, hw, d.thickness));
  layout.outer_box = Eigen::AlignedBox3d(Eigen::Vector3d(-w, -hw - w, -w),
                                         Eigen::Vector3d(d.length + w, hw + w, d.thickness + w));
  double deepest = 0.0;
  for (const auto& j : d.joints) deepest = std::max(deepest, j.depth);
  layout.slab_top = 0.5 * (deepest + d.thickness);  // inside the finger above every apex

  // Four keys on the side rims, placed asymmetrically so the halves fit one way only.
  const double y_rim = hw + 0.5 * w;
  for (const auto& [fraction, side] :
       {std::pair{0.2, -1.0}, std::pair{0.7, -1.0}, std::pair{0.35, 1.0}, std::pair{0.85, 1.0}}) {
    layout.keys.push_back(make_key(Eigen::Vector3d(fraction * d.length, side * y_rim, 0.0),
                                   o.key_diameter, o.clearance));
  }

  // Tendon tube holes through both end walls (and the wedges), on each tendon's line.
  const double hole_radius = 0.5 * (o.tube_diameter + o.clearance);
  for (const auto& path : d.tendon_paths()) {
    Channel hole;
    hole.name = std::string(path.side == TendonSide::flexor ? "flexor" : "extensor") +
                (path.lateral == 0 ? "_y-" : "_y+");
    hole.start = Eigen::Vector3d(-w - kOvershoot, path.exit.y(), path.exit.z());
    hole.end = Eigen::Vector3d(d.length + w + kOvershoot, path.exit.y(), path.exit.z());
    hole.start_radius = hole.end_radius = hole_radius;
    layout.tendon_holes.push_back(hole);
  }

  // The back face z = thickness is the cavity's ceiling when poured top-up: spout (a funnel
  // widening outwards) in the middle, vents at both ends where air is trapped last.
  const double ceiling = d.thickness - 0.5 * kOvershoot;
  const double top = d.thickness + w + kOvershoot;
  const double r_spout = 0.5 * o.spout_diameter;
  const double r_funnel = std::min(r_spout + 0.5 * w, hw + w - kRim - kOvershoot);
  layout.spout = {"spout", Eigen::Vector3d(0.5 * d.length, 0.0, ceiling),
                  Eigen::Vector3d(0.5 * d.length, 0.0, top), r_spout, r_funnel};
  const double r_vent = 0.5 * o.vent_diameter;
  for (double x : {r_vent + 0.002, d.length - r_vent - 0.002}) {
    layout.vents.push_back({x < 0.5 * d.length ? "vent_base" : "vent_tip",
                            Eigen::Vector3d(x, 0.0, ceiling), Eigen::Vector3d(x, 0.0, top), r_vent,
                            r_vent});
  }

  // The pilot rod for the mount screw: through the base end wall on the finger axis.
  if (o.pilot_diameter > 0.0) {
    const double r = 0.5 * (o.pilot_diameter + o.clearance);
    layout.pilot = Channel{"mount_pilot", Eigen::Vector3d(-w - kOvershoot, 0.0, 0.5 * d.thickness),
                           Eigen::Vector3d(kOvershoot, 0.0, 0.5 * d.thickness), r, r};
  }
  return layout;
}

double tube_volume_in_finger(const FingerDesign& d, double diameter) {
  // Per tube: the integral over its round cross-section of the length of its line inside the
  // finger, L minus the cutout gaps 2 (depth - z) tan(angle/2) where z < depth. With
  // z = z_axis + r sin(theta) the chord weight 2 r^2 cos^2(theta) is smooth, so the midpoint
  // rule in theta converges fast (the length is piecewise linear in z).
  const double r = 0.5 * diameter;
  const int n = 2000;
  const double step = std::numbers::pi / n;
  double volume = 0.0;
  for (const auto& path : d.tendon_paths()) {
    for (int i = 0; i < n; ++i) {
      const double theta = -0.5 * std::numbers::pi + (i + 0.5) * step;
      const double z = path.exit.z() + r * std::sin(theta);
      double inside = d.length;
      for (const auto& j : d.joints) {
        if (z < j.depth) inside -= 2.0 * (j.depth - z) * std::tan(0.5 * j.wedge_angle);
      }
      volume += 2.0 * r * r * std::cos(theta) * std::cos(theta) * step * inside;
    }
  }
  return volume;
}

}  // namespace softdrone
