// The cutout faces found on a CGAL mesh of Design 2 (lib/softdrone/mesh/cutout_faces.hpp): they
// cover the designed faces (area), lie on them, point into the gap, and a wrong frame is refused.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "softdrone/io/input_error.hpp"
#include "softdrone/mesh/cutout_faces.hpp"
#include "test_support.hpp"

namespace softdrone {
namespace {

double area(const TetMesh& mesh, const Eigen::MatrixXi& triangles, Eigen::Vector3d* normal) {
  double sum = 0.0;
  Eigen::Vector3d n_sum = Eigen::Vector3d::Zero();
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    const Eigen::Vector3d a = mesh.nodes.row(triangles(f, 0)).transpose();
    const Eigen::Vector3d b = mesh.nodes.row(triangles(f, 1)).transpose();
    const Eigen::Vector3d c = mesh.nodes.row(triangles(f, 2)).transpose();
    const Eigen::Vector3d n = (b - a).cross(c - a);
    sum += 0.5 * n.norm();
    n_sum += 0.5 * n;
  }
  if (normal) *normal = n_sum.normalized();
  return sum;
}

TEST(CutoutFaces, CoverEachDesignedFaceAndPointIntoTheGap) {
  const FingerDesign& d = test::design2();
  const FingerMesh& m = test::design2_mesh();
  const std::vector<FacingSurfaces> faces = find_cutout_faces(d, m.mesh);
  ASSERT_EQ(faces.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const JointCutout& j = d.joints[i];
    const double half = 0.5 * j.wedge_angle;
    // Each face is a depth / cos(half) by width rectangle. The mesher leaves a shallow pit
    // (~0.1 mm deep, a few mm wide) where each flexor crosses the face, whose boundary
    // triangles are off the plane: the found triangles cover 95 % (90-degree cutouts at the
    // test's 6 mm edge) to 100 % of the face, never more.
    const double designed = d.width * j.depth / std::cos(half);
    for (int side = 0; side < 2; ++side) {
      const Eigen::MatrixXi& t = side == 0 ? faces[i].first : faces[i].second;
      Eigen::Vector3d normal;
      const double found = area(m.mesh, t, &normal);
      EXPECT_GT(found, 0.93 * designed) << faces[i].name;
      EXPECT_LT(found, (1.0 + 1e-9) * designed) << faces[i].name;
      // Outward (into the gap): +x for the proximal face, -x for the distal one, and -z.
      const Eigen::Vector3d expected((side == 0 ? 1.0 : -1.0) * std::cos(half), 0.0,
                                     -std::sin(half));
      EXPECT_GT(normal.dot(expected), 1.0 - 1e-9) << faces[i].name;
      // Every vertex within the design's solid boundary and on the right side of the cutout.
      for (Eigen::Index f = 0; f < t.rows(); ++f)
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3d p = m.mesh.nodes.row(t(f, k)).transpose();
          EXPECT_TRUE(d.contains(p, 1e-6));
          const double along = side == 0 ? p.x() - j.position : j.position - p.x();
          EXPECT_LE(along, 1e-6);  // on its own side of the cutout centre
        }
    }
  }
}

TEST(CutoutFaces, AMeshInAnotherFrameIsRefused) {
  const FingerMesh& m = test::design2_mesh();
  TetMesh moved = m.mesh;
  moved.nodes.col(0).array() += 0.003;  // shifted 3 mm along the finger: no face matches
  EXPECT_THROW(find_cutout_faces(test::design2(), moved), ComputationError);
}

}  // namespace
}  // namespace softdrone
