#include "softdrone/mesh/sliver_removal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "softdrone/mesh/mesh_quality.hpp"
#include "softdrone/mesh/structured_box_mesh.hpp"

namespace softdrone {
namespace {

constexpr double kSide = 0.04;  // m, the box [0, 0.04]^3 in 4 x 4 x 4 cells
constexpr int kCells = 4;

int node_index(int i, int j, int k) {
  return i + (kCells + 1) * (j + (kCells + 1) * k);
}

bool on_face(double c) {
  return c == 0.0 || c == kSide;
}

// A structured box whose vertices are pushed about inside the set sliver removal may move them
// in (interior ones anywhere, face ones within their face, edge ones along their edge, those on
// the feature line y = z = 0.02 along it), far enough to leave slivers but no inverted tet.
TetMesh perturbed_box() {
  TetMesh mesh =
      structured_box_mesh(Eigen::Vector3d::Constant(kSide), Eigen::Vector3i::Constant(kCells));
  std::mt19937 random(7);
  std::uniform_real_distribution<double> push(-0.4 * kSide / kCells, 0.4 * kSide / kCells);
  for (int k = 0; k <= kCells; ++k)
    for (int j = 0; j <= kCells; ++j)
      for (int i = 0; i <= kCells; ++i) {
        const bool on_line = j == 2 && k == 2;
        Eigen::Vector3d p = mesh.nodes.row(node_index(i, j, k)).transpose();
        for (int d = 0; d < 3; ++d) {
          const double amount = push(random);
          if (on_face(p[d]) || (on_line && d > 0) || (on_line && (i == 0 || i == kCells))) continue;
          p[d] += amount;
        }
        mesh.nodes.row(node_index(i, j, k)) = p.transpose();
      }
  return mesh;
}

TEST(SliverRemoval, LiftsTheSmallestAngleOfAPerturbedBoxAndKeepsFacesEdgesAndLines) {
  TetMesh mesh = perturbed_box();
  const TetMesh before = mesh;
  const MeshQuality q0 = mesh_quality(before);
  ASSERT_GT(q0.min_tet_volume, 0.0);
  ASSERT_LT(q0.min_dihedral_deg, 10.0);  // the set-up has slivers to remove

  const FeatureLine line{{0.0, 0.02, 0.02}, {kSide, 0.02, 0.02}};
  const int kept = node_index(2, 0, 2);  // a face vertex that must stay
  SliverRemovalOptions options;
  options.target_deg = 12.0;
  const SliverRemovalReport r = remove_slivers(mesh, {line}, {kept}, options);

  const MeshQuality q = mesh_quality(mesh);
  EXPECT_NEAR(r.min_dihedral_before_deg, q0.min_dihedral_deg, 1e-12);
  EXPECT_NEAR(r.min_dihedral_after_deg, q.min_dihedral_deg, 1e-12);
  EXPECT_GT(r.slivers_before, 0);
  EXPECT_EQ(r.slivers_after, 0);
  EXPECT_GE(q.min_dihedral_deg, options.target_deg);
  EXPECT_GT(q.min_tet_volume, 0.0);
  EXPECT_GT(r.moved_vertices, 0);
  // The box stays the box: the same volume, every face vertex on its face.
  EXPECT_NEAR(q.volume, kSide * kSide * kSide, 1e-15);
  for (Eigen::Index n = 0; n < mesh.nodes.rows(); ++n) {
    for (int d = 0; d < 3; ++d) {
      if (on_face(before.nodes(n, d))) {
        EXPECT_NEAR(mesh.nodes(n, d), before.nodes(n, d), 1e-15);
      }
    }
    int faces = 0;
    for (int d = 0; d < 3; ++d) faces += on_face(before.nodes(n, d)) ? 1 : 0;
    if (faces == 3) {
      EXPECT_EQ(mesh.nodes.row(n), before.nodes.row(n)) << "corner " << n;
    }
  }
  EXPECT_EQ(mesh.nodes.row(kept), before.nodes.row(kept));
  // The feature line's vertices slide along it only, its end points stay.
  for (int i = 0; i <= kCells; ++i) {
    const int n = node_index(i, 2, 2);
    EXPECT_EQ(mesh.nodes(n, 1), 0.02);
    EXPECT_EQ(mesh.nodes(n, 2), 0.02);
    if (i == 0 || i == kCells) {
      EXPECT_EQ(mesh.nodes.row(n), before.nodes.row(n));
    }
  }
  // Work was done along the line too (its vertices were pushed off their good places).
  bool line_moved = false;
  for (int i = 1; i < kCells; ++i)
    line_moved |= mesh.nodes(node_index(i, 2, 2), 0) != before.nodes(node_index(i, 2, 2), 0);
  EXPECT_TRUE(line_moved);
}

TEST(SliverRemoval, LeavesGoodMeshesAndKeptVerticesAlone) {
  TetMesh good =
      structured_box_mesh(Eigen::Vector3d::Constant(kSide), Eigen::Vector3i::Constant(kCells));
  const TetMesh before = good;
  const SliverRemovalReport r = remove_slivers(good, {}, {});
  EXPECT_EQ(r.slivers_before, 0);
  EXPECT_EQ(r.moved_vertices, 0);
  EXPECT_EQ(good.nodes, before.nodes);

  // With every vertex kept nothing can move: the report says so and the mesh is unchanged.
  TetMesh stuck = perturbed_box();
  const TetMesh stuck_before = stuck;
  std::vector<int> all(static_cast<std::size_t>(stuck.nodes.rows()));
  for (std::size_t n = 0; n < all.size(); ++n) all[n] = static_cast<int>(n);
  const SliverRemovalReport s = remove_slivers(stuck, {}, all);
  EXPECT_EQ(s.moved_vertices, 0);
  EXPECT_EQ(s.slivers_after, s.slivers_before);
  EXPECT_EQ(stuck.nodes, stuck_before.nodes);
}

}  // namespace
}  // namespace softdrone
