#include "softdrone/mesh/cgal_finger_mesher.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "softdrone/geometry/finger_surface.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/mesh/finger_assembly.hpp"
#include "softdrone/mesh/mesh_quality.hpp"
#include "softdrone/mesh/surface_topology.hpp"
#include "test_support.hpp"

namespace softdrone {
namespace {
using test::design2;
using test::design2_mesh;

TEST(MeshFinger, VolumeMatchesTheDesignWithinHalfAPercent) {
  const FingerMesh& m = design2_mesh();
  EXPECT_NEAR(mesh_volume(m.mesh), design2().volume(), 0.005 * design2().volume());
}

TEST(MeshFinger, EveryTetIsPositivelyOrientedAndInsideTheSolid) {
  const FingerMesh& m = design2_mesh();
  ASSERT_GT(m.mesh.tets.rows(), 100);
  for (int t = 0; t < m.mesh.tets.rows(); ++t) EXPECT_GT(tet_signed_volume6(m.mesh, t), 0.0);
  for (Eigen::Index n = 0; n < m.mesh.nodes.rows(); ++n) {
    EXPECT_TRUE(design2().contains(m.mesh.nodes.row(n).transpose(), 1e-9)) << "node " << n;
  }
  const MeshQuality q = mesh_quality(m.mesh);
  EXPECT_GT(q.min_tet_volume, 0.0);
  EXPECT_GE(q.min_dihedral_deg, kMinDihedralDeg);
  EXPECT_LT(q.max_dihedral_deg, 179.0);
}

// The shipped designs at the default edge length: no sliver (sliver removal moves the vertices
// CGAL's optimisers keep, the tendon and edge ones along their lines), the features and the
// volume as before.
TEST(MeshFinger, ShippedDesignsHaveNoDihedralAngleBelowTenDegrees) {
  for (const char* file : {"design1.json", "design2.json"}) {
    const FingerDesign d = load_finger_design(test::kGeometry / file);
    const FingerMesh m = mesh_finger(d);
    const MeshQuality q = mesh_quality(m.mesh);
    EXPECT_GE(q.min_dihedral_deg, kMinDihedralDeg) << file;
    EXPECT_EQ(q.tets_below_10_deg, 0) << file;
    EXPECT_NEAR(q.volume, d.volume(), 0.001 * d.volume()) << file;
    EXPECT_GT(q.min_tet_volume, 0.0) << file;
    ASSERT_EQ(m.tendons.size(), 4u) << file;
    for (const auto& tendon : m.tendons) EXPECT_GE(tendon.nodes.size(), 10u) << file;
  }
}

TEST(MeshFinger, BoundaryIsClosedManifoldAndOutward) {
  const FingerMesh& m = design2_mesh();
  const SurfaceTopology topo = analyze_surface(boundary_surface(m.mesh));
  EXPECT_EQ(topo.boundary_edges, 0);
  EXPECT_EQ(topo.non_manifold_edges, 0);
  EXPECT_EQ(topo.misoriented_edges, 0);
  EXPECT_EQ(topo.euler_characteristic(), 2);
  EXPECT_NEAR(topo.signed_volume, mesh_volume(m.mesh), 1e-12);
}

TEST(MeshFinger, PinsAreExactlyTheMountingFaceNodes) {
  const FingerMesh& m = design2_mesh();
  ASSERT_GE(m.pins.size(), 4u);  // at least the four corners of the mounting face
  std::vector<bool> pinned(static_cast<std::size_t>(m.mesh.nodes.rows()), false);
  for (int n : m.pins) pinned[static_cast<std::size_t>(n)] = true;
  for (Eigen::Index n = 0; n < m.mesh.nodes.rows(); ++n) {
    EXPECT_EQ(pinned[static_cast<std::size_t>(n)], std::abs(m.mesh.nodes(n, 0)) < 1e-12);
  }
}

TEST(MeshFinger, FingertipIsTheNodeNearestTheTipPoint) {
  const FingerMesh& m = design2_mesh();
  ASSERT_FALSE(m.fingertips.empty());
  const Eigen::Vector3d tip = design2().fingertip_point();
  const double best = (m.mesh.nodes.rowwise() - tip.transpose()).rowwise().norm().minCoeff();
  for (int n : m.fingertips) {
    EXPECT_NEAR((m.mesh.nodes.row(n).transpose() - tip).norm(), best, 1e-12);
    EXPECT_NEAR(m.mesh.nodes(n, 0), design2().length, 1e-12);  // on the tip face
  }
  EXPECT_LT(best, test::kTestEdgeLength);
}

// The tendon node paths follow the designed routing within half an edge length, and the
// attachment, exit and cutout crossings are nodes (via points, Sec. 2.2.2).
TEST(MeshFinger, TendonNodesFollowTheDesignedRouting) {
  const FingerMesh& m = design2_mesh();
  const auto paths = design2().tendon_paths();
  ASSERT_EQ(m.tendons.size(), paths.size());
  const double h = test::kTestEdgeLength;
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const auto& path = paths[k];
    const auto& tendon = m.tendons[k];
    EXPECT_EQ(tendon.side, path.side);
    EXPECT_EQ(tendon.lateral, path.lateral);
    ASSERT_GE(tendon.nodes.size(), 2u);
    auto node = [&](std::size_t i) {
      return Eigen::Vector3d(m.mesh.nodes.row(tendon.nodes[i]).transpose());
    };
    EXPECT_LT((node(0) - path.attachment).norm(), 1e-9);
    EXPECT_LT((node(tendon.nodes.size() - 1) - path.exit).norm(), 1e-9);
    for (std::size_t i = 0; i + 1 < tendon.nodes.size(); ++i) {
      EXPECT_GT(node(i).x(), node(i + 1).x());  // ordered from the tip to the base
    }
    // Every designed point of the path (attachment to exit, straight across the cutouts) is
    // within h/2 of the tendon's node polyline.
    auto polyline_distance = [&](const Eigen::Vector3d& p) {
      double best = 1e9;
      for (std::size_t i = 0; i + 1 < tendon.nodes.size(); ++i) {
        const Eigen::Vector3d a = node(i), d = node(i + 1) - node(i);
        const double s = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
        best = std::min(best, (a + s * d - p).norm());
      }
      return best;
    };
    for (int s = 0; s <= 200; ++s) {
      const Eigen::Vector3d p = path.attachment + (path.exit - path.attachment) * (s / 200.0);
      EXPECT_LE(polyline_distance(p), 0.5 * h) << "tendon " << k << " at x = " << p.x();
    }
    for (const auto& span : tendon_material_spans(design2(), path)) {
      // Inside material the via points are spaced like the mesh (at most ~1.5 edge lengths).
      for (std::size_t i = 0; i + 1 < tendon.nodes.size(); ++i) {
        if (node(i).x() <= span[0] + 1e-12 && node(i + 1).x() >= span[1] - 1e-12) {
          EXPECT_LE(node(i).x() - node(i + 1).x(), 1.5 * h) << "tendon " << k;
        }
      }
      // The span ends (cutout face crossings) are nodes.
      for (double x_end : span) {
        bool found = false;
        for (std::size_t i = 0; i < tendon.nodes.size(); ++i)
          found |= std::abs(node(i).x() - x_end) < 1e-9;
        EXPECT_TRUE(found) << "tendon " << k << " has no node at x = " << x_end;
      }
    }
    for (std::size_t i = 0; i < tendon.nodes.size(); ++i) {
      EXPECT_NEAR(node(i).y(), path.attachment.y(), 1e-12);
      EXPECT_NEAR(node(i).z(), path.attachment.z(), 1e-12);
    }
  }
  // Flexors cross the three cutouts (4 spans); extensors run above the apexes (1 span).
  EXPECT_EQ(tendon_material_spans(design2(), paths[0]).size(), 4u);
  EXPECT_EQ(tendon_material_spans(design2(), paths[2]).size(), 1u);
}

TEST(MeshFinger, IsDeterministic) {
  MeshingOptions o;
  o.edge_length = 0.008;
  o.optimize = false;
  const FingerMesh a = mesh_finger(design2(), o);
  const FingerMesh b = mesh_finger(design2(), o);
  ASSERT_EQ(a.mesh.nodes.rows(), b.mesh.nodes.rows());
  ASSERT_EQ(a.mesh.tets.rows(), b.mesh.tets.rows());
  EXPECT_EQ(a.mesh.nodes, b.mesh.nodes);
  EXPECT_EQ(a.mesh.tets, b.mesh.tets);
  EXPECT_EQ(a.pins, b.pins);
  // And a coarse unoptimized mesh is still valid.
  EXPECT_NEAR(mesh_volume(a.mesh), design2().volume(), 0.005 * design2().volume());
}

TEST(MeshFinger, Even60MeshesWithTheRightVolume) {
  const FingerDesign d = load_finger_design(test::kGeometry / "even60.json");
  MeshingOptions o;
  o.edge_length = 0.008;
  o.optimize = false;  // exudation only, to keep the suite fast
  const FingerMesh m = mesh_finger(d, o);
  EXPECT_NEAR(mesh_volume(m.mesh), d.volume(), 0.005 * d.volume());
  EXPECT_TRUE(analyze_surface(boundary_surface(m.mesh)).closed_manifold_oriented());
  EXPECT_EQ(m.tendons.size(), 4u);
}

TEST(MeshFinger, OptionsAreValidated) {
  MeshingOptions o;
  o.edge_length = -1.0;
  try {
    mesh_finger(design2(), o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("edge_length_m"), std::string::npos);
  }
  o = MeshingOptions{};
  o.cell_radius_edge_ratio = 1.0;
  EXPECT_THROW(o.validate("x.json"), InputError);
}

TEST(MeshGripper, FourPlacedCopiesWithRenumberedMarkers) {
  const FingerMesh& m = design2_mesh();
  const FingerMesh g = mesh_gripper(m, design2());
  const auto nn = static_cast<int>(m.mesh.nodes.rows());
  ASSERT_EQ(g.mesh.nodes.rows(), 4 * nn);
  EXPECT_NEAR(mesh_volume(g.mesh), 4 * mesh_volume(m.mesh), 1e-12);
  for (int t = 0; t < g.mesh.tets.rows(); ++t) EXPECT_GT(tet_signed_volume6(g.mesh, t), 0.0);
  ASSERT_EQ(g.tendons.size(), 16u);
  const auto placements = design2().finger_placements();
  const int tip = m.fingertips[0];
  for (int f = 0; f < 4; ++f) {
    const Eigen::Vector3d expected = placements[static_cast<std::size_t>(f)] *
                                     Eigen::Vector3d(m.mesh.nodes.row(tip).transpose());
    EXPECT_LT((Eigen::Vector3d(g.mesh.nodes.row(f * nn + tip).transpose()) - expected).norm(),
              1e-12);
  }
}

// One positively oriented tet on the corners (rows of X).
TetMesh single_tet(const Eigen::Matrix<double, 4, 3>& x) {
  TetMesh t;
  t.nodes = x;
  t.tets.resize(1, 4);
  t.tets << 0, 1, 2, 3;
  if (tet_signed_volume6(t, 0) < 0) std::swap(t.tets(0, 2), t.tets(0, 3));
  return t;
}

TEST(MeshQualityReport, RegularTetHasTheClosedFormAngles) {
  Eigen::Matrix<double, 4, 3> x;
  x << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
  const TetMesh t = single_tet(x);
  const MeshQuality q = mesh_quality(t);
  const double dihedral = std::acos(1.0 / 3.0) * 180.0 / std::numbers::pi;
  EXPECT_NEAR(q.min_dihedral_deg, dihedral, 1e-9);
  EXPECT_NEAR(q.max_dihedral_deg, dihedral, 1e-9);
  EXPECT_NEAR(q.max_radius_edge_ratio, std::sqrt(6.0) / 4.0, 1e-12);
  EXPECT_NEAR(q.volume, 8.0 / 3.0, 1e-12);  // edge 2 sqrt(2): volume a^3 / (6 sqrt 2)
  // All six angles (70.5 degrees) in the [70, 80) bin; no sliver.
  std::array<int, 18> expected{};
  expected[7] = 6;
  EXPECT_EQ(q.dihedral_histogram, expected);
  EXPECT_EQ(q.tets_below_10_deg, 0);
}

TEST(MeshQualityReport, ASliverIsCountedAndBinned) {
  // A flattened tet: the regular one squashed to 5 % of its height along z.
  Eigen::Matrix<double, 4, 3> x;
  x << 1, 1, 0.05, 1, -1, -0.05, -1, 1, -0.05, -1, -1, 0.05;
  const TetMesh t = single_tet(x);
  const MeshQuality q = mesh_quality(t);
  const auto angles = tet_dihedral_angles(t, 0);
  std::array<int, 18> expected{};
  for (const double a : angles) ++expected[static_cast<std::size_t>(a * 18.0 / std::numbers::pi)];
  EXPECT_EQ(q.dihedral_histogram, expected);
  EXPECT_LT(q.min_dihedral_deg, 10.0);
  EXPECT_GT(q.max_dihedral_deg, 170.0);
  EXPECT_EQ(q.tets_below_10_deg, 1);
  EXPECT_NEAR(tet_min_dihedral_deg(t)[0], q.min_dihedral_deg, 1e-12);
}

TEST(MeshQualityReport, RightCornerTetAngles) {
  TetMesh t;
  t.nodes.resize(4, 3);
  t.nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  t.tets.resize(1, 4);
  t.tets << 0, 1, 2, 3;
  const auto angles = tet_dihedral_angles(t, 0);
  // Edges at the origin meet at right angles; the others at acos(1/sqrt(3)).
  EXPECT_NEAR(angles[0], std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(angles[5], std::acos(1.0 / std::sqrt(3.0)), 1e-12);
  // Circumcentre (1/2, 1/2, 1/2): R = sqrt(3)/2, shortest edge 1.
  EXPECT_NEAR(tet_radius_edge_ratio(t, 0), std::sqrt(3.0) / 2.0, 1e-12);
}
}  // namespace
}  // namespace softdrone
