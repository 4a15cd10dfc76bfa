#include "softdrone/geometry/finger_surface.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace softdrone {
namespace {
const std::filesystem::path kGeometry = std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry";

TEST(FingerProfile, IsTheRectangleWithThreeNotches) {
  const FingerDesign d = load_finger_design(kGeometry / "design2.json");
  const Eigen::MatrixX2d p = finger_profile(d);
  ASSERT_EQ(p.rows(), 13);
  // Shoelace area of the counter-clockwise profile = volume / width.
  double area = 0.0;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const Eigen::Index j = (i + 1) % p.rows();
    area += 0.5 * (p(i, 0) * p(j, 1) - p(j, 0) * p(i, 1));
  }
  EXPECT_NEAR(area * d.width, d.volume(), 1e-15);
  for (int k = 0; k < 3; ++k) {
    const auto& j = d.joints[static_cast<std::size_t>(k)];
    EXPECT_NEAR(p(2 + 3 * k, 0), j.position, 1e-15);  // apex
    EXPECT_NEAR(p(2 + 3 * k, 1), j.depth, 1e-15);
  }
}

TEST(TendonSpans, FlexorsCrossEachCutoutWhereItsFacesAre) {
  const FingerDesign d = load_finger_design(kGeometry / "design2.json");
  const auto paths = d.tendon_paths();
  const auto spans = tendon_material_spans(d, paths[0]);
  ASSERT_EQ(spans.size(), 4u);
  EXPECT_DOUBLE_EQ(spans.front()[0], paths[0].attachment.x());
  EXPECT_DOUBLE_EQ(spans.back()[1], 0.0);
  const double z = paths[0].attachment.z();
  for (int k = 0; k < 3; ++k) {
    const auto& j = d.joints[static_cast<std::size_t>(2 - k)];
    const double gap = (j.depth - z) * std::tan(0.5 * j.wedge_angle);
    EXPECT_NEAR(spans[static_cast<std::size_t>(k)][1], j.position + gap, 1e-15);
    EXPECT_NEAR(spans[static_cast<std::size_t>(k) + 1][0], j.position - gap, 1e-15);
    // The crossing points lie on the cutout faces: on the solid's boundary.
    EXPECT_TRUE(d.contains({j.position + gap, paths[0].attachment.y(), z}, 1e-12));
    EXPECT_FALSE(d.contains({j.position, paths[0].attachment.y(), z}));
  }
  // Extensors pass behind the apexes of the shipped designs.
  EXPECT_EQ(tendon_material_spans(d, paths[3]).size(), 1u);
}
}  // namespace
}  // namespace softdrone
