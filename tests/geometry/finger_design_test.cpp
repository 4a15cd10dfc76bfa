#include "softdrone/geometry/finger_design.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {
const std::filesystem::path kGeometry = std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry";

TEST(FingerDesign, Design2SegmentsFollowTheHumanRatio) {
  const FingerDesign d = load_finger_design(kGeometry / "design2.json");
  const auto s = d.segment_lengths();
  EXPECT_NEAR(s[0] + s[1] + s[2] + s[3], 0.2, 1e-12);
  // The metacarpal is measured from the middle of the palm (Fig. 3-2).
  const double unit = s[3];
  EXPECT_NEAR(d.metacarpal_length() / unit, 3.5, 1e-9);
  EXPECT_NEAR(s[1] / unit, 2.5, 1e-9);
  EXPECT_NEAR(s[2] / unit, 1.5, 1e-9);
  EXPECT_NEAR(d.joints[0].wedge_angle, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(d.joints[2].wedge_angle, std::numbers::pi / 6, 1e-12);
}

TEST(FingerDesign, Even60HasEvenlySpacedJoints) {
  const FingerDesign d = load_finger_design(kGeometry / "even60.json");
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(d.joints[static_cast<std::size_t>(i)].position, 0.05 * (i + 1), 1e-12);
}

TEST(FingerDesign, PlacementsPutTheMountFaceOnThePalmEdge) {
  const FingerDesign d = load_finger_design(kGeometry / "design2.json");
  const auto placements = d.finger_placements();
  ASSERT_EQ(placements.size(), 4u);
  for (int f = 0; f < 4; ++f) {
    const Eigen::Vector3d centre =
        placements[static_cast<std::size_t>(f)] * Eigen::Vector3d(0, 0, 0.5 * d.thickness);
    EXPECT_NEAR(std::abs(centre.x()), 0.07, 1e-12);
    EXPECT_NEAR(std::abs(centre.y()), 0.035, 1e-12);
    EXPECT_NEAR(centre.z(), 0.0, 1e-12);
    // Fingers point outwards and 45 degrees down.
    const Eigen::Vector3d along = placements[static_cast<std::size_t>(f)].linear().col(0);
    EXPECT_NEAR(along.z(), -std::sqrt(0.5), 1e-12);
    EXPECT_GT(along.x() * centre.x(), 0.0);
    EXPECT_NEAR(placements[static_cast<std::size_t>(f)].linear().determinant(), 1.0, 1e-12);
  }
  // Finger 2 faces finger 0 across the palm.
  const Eigen::Vector3d tip0 = placements[0] * d.fingertip_point();
  const Eigen::Vector3d tip2 = placements[2] * d.fingertip_point();
  EXPECT_NEAR(tip0.x(), -tip2.x(), 1e-12);
  EXPECT_NEAR(tip0.y(), tip2.y(), 1e-12);
}

TEST(FingerDesign, VolumeMatchesCutoutGeometry) {
  const FingerDesign d = load_finger_design(kGeometry / "design2.json");
  double removed = 0;
  for (const auto& j : d.joints) removed += j.depth * j.depth * std::tan(0.5 * j.wedge_angle);
  EXPECT_NEAR(d.volume(), d.width * (d.length * d.thickness - removed), 1e-15);
  EXPECT_FALSE(d.contains({d.joints[0].position, 0, 0.001}));
  EXPECT_TRUE(d.contains({d.joints[0].position, 0, d.joints[0].depth + 0.001}));
}

TEST(FingerDesign, TendonsStartAtTheTipAndExitAtTheBase) {
  const FingerDesign d = load_finger_design(kGeometry / "design2.json");
  const auto paths = d.tendon_paths();
  ASSERT_EQ(paths.size(), 4u);
  for (const auto& p : paths) {
    EXPECT_TRUE(d.contains(p.attachment));
    EXPECT_NEAR(p.exit.x(), 0.0, 0.0);
  }
}
}  // namespace
}  // namespace softdrone
