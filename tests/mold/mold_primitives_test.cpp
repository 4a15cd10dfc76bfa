// Mold building blocks that need no booleans: primitives, lay-flat, option checks, layout.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/mold/lay_flat.hpp"
#include "softdrone/mold/mold.hpp"
#include "softdrone/mold/solid_ops.hpp"
#include "softdrone/mold/solid_primitives.hpp"

namespace softdrone {
namespace {
const std::filesystem::path kGeometry = std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry";

TEST(SolidPrimitives, BoxIsAClosedOutwardSolidOfItsVolume) {
  const TriMesh box = box_surface({Eigen::Vector3d(-1, 0, 2), Eigen::Vector3d(2, 0.5, 4)});
  EXPECT_NEAR(signed_volume(box), 3.0 * 0.5 * 2.0, 1e-12);
  const SolidCheck check = check_solid(box);
  EXPECT_TRUE(check.ok()) << check.failures();
  // Every face normal points away from the centre.
  const Eigen::Vector3d centre(0.5, 0.25, 3.0);
  for (Eigen::Index f = 0; f < box.faces.rows(); ++f) {
    const Eigen::Vector3d a = box.vertices.row(box.faces(f, 0)).transpose();
    const Eigen::Vector3d b = box.vertices.row(box.faces(f, 1)).transpose();
    const Eigen::Vector3d c = box.vertices.row(box.faces(f, 2)).transpose();
    EXPECT_GT((b - a).cross(c - a).dot(a - centre), 0.0) << "face " << f;
  }
}

TEST(SolidPrimitives, FrustumVolumeMatchesTheClosedForm) {
  const Eigen::Vector3d start(0.1, -0.2, 0.3);
  const Eigen::Vector3d end = start + Eigen::Vector3d(0.3, 0.4, 1.2);  // length 1.3
  for (int sides : {8, 24}) {
    const TriMesh f = frustum_surface(start, end, 0.2, 0.05, sides);
    EXPECT_NEAR(signed_volume(f), frustum_volume(1.3, 0.2, 0.05, sides), 1e-12);
    EXPECT_TRUE(check_solid(f).ok());
    // The inscribed round frustum lies inside the polygonal one.
    const Eigen::Vector3d axis = (end - start).normalized();
    const Eigen::Vector3d side = axis.cross(Eigen::Vector3d::UnitX()).normalized();
    const Eigen::Vector3d mid = start + 0.65 * axis;  // halfway along the length 1.3
    const double r_mid = 0.2 + (0.65 / 1.3) * (0.05 - 0.2);
    Eigen::MatrixX3d points(2, 3);
    points.row(0) = (mid + 0.999 * r_mid * side).transpose();
    points.row(1) = (mid + 1.2 * r_mid * side).transpose();
    const auto inside = side_of_surface(f, points);
    EXPECT_EQ(inside[0], 1);
    EXPECT_EQ(inside[1], -1);
    EXPECT_TRUE(inside_frustum(points.row(0).transpose(), start, end, 0.2, 0.05));
    EXPECT_FALSE(inside_frustum(points.row(1).transpose(), start, end, 0.2, 0.05));
  }
  // Circumscribed polygon area n r^2 tan(pi/n) tends to the circle's.
  EXPECT_NEAR(frustum_volume(1.0, 1.0, 1.0, 1000), std::numbers::pi, 1e-4);
}

TEST(LayFlat, PutsTheLargestSupportingFaceOnTheBed) {
  // A slab 3 x 2 x 0.5 standing on its small face, then tilted: the 3 x 2 face must go down.
  TriMesh slab = box_surface({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.5, 3, 2)});
  Eigen::Isometry3d tilt = Eigen::Isometry3d::Identity();
  tilt.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  tilt.translation() << 5, -2, 1;
  slab = transformed(slab, tilt);
  const FlatFace face = largest_flat_face(slab);
  EXPECT_NEAR(face.area, 6.0, 1e-9);
  const TriMesh flat = transformed(slab, lay_flat_transform(slab, face));
  const Eigen::AlignedBox3d box = bounding_box(flat);
  EXPECT_NEAR(box.min().z(), 0.0, 1e-12);
  EXPECT_NEAR(box.max().z(), 0.5, 1e-12);
  EXPECT_NEAR(box.min().x(), 0.0, 1e-12);
  EXPECT_NEAR(box.min().y(), 0.0, 1e-12);
  EXPECT_NEAR(signed_volume(flat), 3.0, 1e-9);  // a rotation, not a reflection
}

TEST(LayFlat, IgnoresALargeFaceThatIsNotOnTheHull) {
  // A 10 x 10 x 1 plate with a small block below it: the plate's underside (listed first) is
  // as large as its top but not a supporting plane, so the top must be chosen.
  const TriMesh plate = box_surface({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 10, 1)});
  const TriMesh block = box_surface({Eigen::Vector3d(0, 0, -6), Eigen::Vector3d(1, 1, -5)});
  const FlatFace face = largest_flat_face(concatenated(plate, block));
  EXPECT_NEAR(face.area, 100.0, 1e-9);
  EXPECT_NEAR(face.normal.z(), 1.0, 1e-12);
  EXPECT_NEAR(face.offset, 1.0, 1e-12);
}

void expect_rejected(const MoldOptions& o, const FingerDesign& d, const std::string& option) {
  try {
    validate_mold_options(o, d);
    ADD_FAILURE() << "accepted bad " << option;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), option) << e.what();
    EXPECT_NE(std::string(e.what()).find("allowed"), std::string::npos) << e.what();
  }
}

TEST(MoldOptions, BadValuesNameTheOptionAndTheAllowedRange) {
  const FingerDesign d = load_finger_design(kGeometry / "design2.json");
  MoldOptions o;
  EXPECT_NO_THROW(validate_mold_options(o, d));
  o.wall = 0.9 * minimum_wall(o);  // thinner than the keys need
  expect_rejected(o, d, "--wall");
  o = {};
  o.wall = 0.2;
  expect_rejected(o, d, "--wall");
  o = {};
  o.clearance = -1e-4;
  expect_rejected(o, d, "--clearance");
  o = {};
  o.tube_diameter = 0.009;  // larger than twice the 3 mm extensor offset
  expect_rejected(o, d, "--tube-diameter");
  o = {};
  o.spout_diameter = d.width;
  expect_rejected(o, d, "--spout-diameter");
  o = {};
  o.pilot_diameter = 0.02;
  expect_rejected(o, d, "--pilot-diameter");
  o = {};
  o.key_diameter = 0.001;
  expect_rejected(o, d, "--key-diameter");
}

TEST(MoldLayout, TendonHolesFollowTheRoutingAndKeysFitTheWall) {
  const FingerDesign d = load_finger_design(kGeometry / "design1.json");
  const MoldOptions o;
  const MoldLayout layout = mold_layout(d, o);
  const auto paths = d.tendon_paths();
  ASSERT_EQ(layout.tendon_holes.size(), paths.size());
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const Channel& hole = layout.tendon_holes[i];
    // Straight along x through both end walls, on the tendon's (y, z).
    EXPECT_LT(hole.start.x(), -o.wall);
    EXPECT_GT(hole.end.x(), d.length + o.wall);
    EXPECT_DOUBLE_EQ(hole.start.y(), paths[i].exit.y());
    EXPECT_DOUBLE_EQ(hole.end.z(), paths[i].attachment.z());
    EXPECT_NEAR(2.0 * hole.start_radius, o.tube_diameter + o.clearance, 1e-15);
  }
  ASSERT_EQ(layout.keys.size(), 4u);
  for (const auto& key : layout.keys) {
    // Inside the side rim with at least 1 mm left either side of the socket.
    const double rim_inner = 0.5 * d.width, rim_outer = 0.5 * d.width + o.wall;
    EXPECT_GE(std::abs(key.base_center.y()) - key.socket_base_radius, rim_inner + 0.001 - 1e-12);
    EXPECT_LE(std::abs(key.base_center.y()) + key.socket_base_radius, rim_outer - 0.001 + 1e-12);
    // The socket's side is the key's side moved out by the clearance along its normal.
    const double slope = (key.base_radius - key.tip_radius) / key.height;
    const double normal_gap =
        (key.socket_base_radius - key.base_radius) / std::sqrt(1 + slope * slope);
    EXPECT_NEAR(normal_gap, o.clearance, 1e-15);
    EXPECT_NEAR(key.socket_height - key.height, o.clearance, 1e-15);
  }
  EXPECT_GT(layout.slab_top, d.joints[0].depth);
  EXPECT_LT(layout.slab_top, d.thickness);
}

TEST(MoldLayout, TubeVolumeMatchesClosedFormsAboveAndBelowTheCutouts) {
  const FingerDesign d = load_finger_design(kGeometry / "design2.json");
  const double r = 0.001;
  const double area = std::numbers::pi * r * r;
  // Extensors run above every cutout (full length); flexors cross the gaps, whose length is
  // linear in z, so the cross-section average is the gap at the tube's axis.
  double flexor_inside = d.length;
  for (const auto& j : d.joints) {
    flexor_inside -= 2.0 * (j.depth - d.tendons.flexor_offset) * std::tan(0.5 * j.wedge_angle);
  }
  const double expected = 2.0 * area * d.length + 2.0 * area * flexor_inside;
  EXPECT_NEAR(tube_volume_in_finger(d, 2.0 * r), expected, 1e-5 * expected);
}

}  // namespace
}  // namespace softdrone
