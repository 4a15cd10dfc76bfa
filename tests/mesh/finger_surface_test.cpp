#include "softdrone/geometry/finger_surface.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "softdrone/io/input_error.hpp"
#include "softdrone/mesh/stl_io.hpp"
#include "softdrone/mesh/surface_topology.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {
const std::filesystem::path kGeometry = std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry";

class FingerSurfaceTest : public ::testing::TestWithParam<const char*> {};

TEST_P(FingerSurfaceTest, ClosedManifoldOutwardWithTheDesignVolume) {
  const FingerDesign d = load_finger_design(kGeometry / GetParam());
  const TriMesh s = finger_surface(d);
  const SurfaceTopology topo = analyze_surface(s);
  EXPECT_EQ(topo.boundary_edges, 0);
  EXPECT_EQ(topo.non_manifold_edges, 0);
  EXPECT_EQ(topo.misoriented_edges, 0);
  EXPECT_EQ(topo.degenerate_faces, 0);
  EXPECT_TRUE(topo.closed_manifold_oriented());
  EXPECT_EQ(topo.euler_characteristic(), 2);  // a sphere: genus 0
  // Outward orientation: the divergence-theorem volume is positive and equals the closed form.
  EXPECT_NEAR(topo.signed_volume, d.volume(), 1e-12 * d.volume());
  // Every vertex lies on the solid's boundary.
  for (Eigen::Index v = 0; v < s.vertices.rows(); ++v) {
    EXPECT_TRUE(d.contains(s.vertices.row(v).transpose(), 1e-12));
  }
}

TEST_P(FingerSurfaceTest, GripperIsFourOutwardCopies) {
  const FingerDesign d = load_finger_design(kGeometry / GetParam());
  const TriMesh g = gripper_surface(d);
  const SurfaceTopology topo = analyze_surface(g);
  EXPECT_TRUE(topo.closed_manifold_oriented());
  EXPECT_EQ(topo.euler_characteristic(), 2 * d.finger_count);
  EXPECT_NEAR(topo.signed_volume, d.finger_count * d.volume(), 1e-9 * d.volume());
}

INSTANTIATE_TEST_SUITE_P(ShippedDesigns, FingerSurfaceTest,
                         ::testing::Values("design1.json", "design2.json", "even60.json"));

TEST(FingerSurface, TopologyCatchesAnOpenAndAFlippedSurface) {
  const FingerDesign d = load_finger_design(kGeometry / "design2.json");
  TriMesh s = finger_surface(d);
  TriMesh flipped = s;
  flipped.faces.row(0) = s.faces.row(0).reverse().eval();
  EXPECT_GT(analyze_surface(flipped).misoriented_edges, 0);
  TriMesh open = s;
  open.faces.conservativeResize(s.faces.rows() - 1, 3);
  EXPECT_EQ(analyze_surface(open).boundary_edges, 3);
  EXPECT_FALSE(analyze_surface(open).closed_manifold_oriented());
}

TEST(StlIo, BinaryRoundTripKeepsConnectivityAndOrientation) {
  const FingerDesign d = load_finger_design(kGeometry / "design2.json");
  const TriMesh s = finger_surface(d);
  const test::TempDir tmp("softdrone_stl");
  const auto path = tmp / "finger.stl";
  write_stl(path, s, "design2 finger");
  EXPECT_EQ(std::filesystem::file_size(path), 84u + 50u * static_cast<unsigned>(s.faces.rows()));
  const TriMesh back = read_stl(path);
  EXPECT_EQ(back.faces.rows(), s.faces.rows());
  EXPECT_EQ(back.vertices.rows(), s.vertices.rows());
  const SurfaceTopology topo = analyze_surface(back);
  EXPECT_TRUE(topo.closed_manifold_oriented());
  EXPECT_NEAR(topo.signed_volume, d.volume(), 1e-6 * d.volume());  // float32 coordinates
}

TEST(StlIo, TruncatedFileIsRejectedNamingIt) {
  const test::TempDir dir("softdrone_stl");
  const auto path = dir / "short.stl";
  {
    std::ofstream out(path, std::ios::binary);
    std::string header(80, ' ');
    out << header << "abcd";  // declares a huge count
  }
  try {
    read_stl(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("short.stl"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("triangles"), std::string::npos);
  }
}
}  // namespace
}  // namespace softdrone
