#include "softdrone/mesh/mesh_io.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "softdrone/io/input_error.hpp"
#include "softdrone/mesh/structured_box_mesh.hpp"
#include "test_support.hpp"

namespace softdrone {
namespace {
namespace fs = std::filesystem;

// A box mesh with markers shaped like a finger's: pins on x = 0, one tip node, two tendons.
FingerMesh marked_box() {
  FingerMesh m;
  m.mesh = structured_box_mesh({0.03, 0.01, 0.01}, {3, 1, 1});
  // Irrational-looking coordinates so that an inexact writer would be caught.
  m.mesh.nodes *= 1.0 / 3.0;
  for (Eigen::Index n = 0; n < m.mesh.nodes.rows(); ++n) {
    if (m.mesh.nodes(n, 0) == 0.0) m.pins.push_back(static_cast<int>(n));
  }
  m.fingertips = {3};
  m.tendons.push_back({TendonSide::flexor, 0, {3, 2, 1, 0}});
  m.tendons.push_back({TendonSide::extensor, 1, {15, 14, 13, 12}});
  return m;
}

void expect_same(const FingerMesh& a, const FingerMesh& b) {
  EXPECT_EQ(a.mesh.nodes, b.mesh.nodes);  // exact: 17 significant digits or binary
  EXPECT_EQ(a.mesh.tets, b.mesh.tets);
  EXPECT_EQ(a.pins, b.pins);
  EXPECT_EQ(a.fingertips, b.fingertips);
  ASSERT_EQ(a.tendons.size(), b.tendons.size());
  for (std::size_t k = 0; k < a.tendons.size(); ++k) {
    EXPECT_EQ(a.tendons[k].side, b.tendons[k].side);
    EXPECT_EQ(a.tendons[k].lateral, b.tendons[k].lateral);
    EXPECT_EQ(a.tendons[k].nodes, b.tendons[k].nodes);
  }
}

TEST(MeshIo, Msh41RoundTripIsExact) {
  const test::TempDir tmp("softdrone_mesh_io_msh41");
  const fs::path& dir = tmp.path();
  const FingerMesh m = marked_box();
  write_msh(dir / "box.msh", m);
  expect_same(m, read_msh(dir / "box.msh"));
  // And for the real finger mesh with its four tendons.
  write_msh(dir / "finger.msh", test::design2_mesh());
  expect_same(test::design2_mesh(), read_mesh_file(dir / "finger.msh"));
}

TEST(MeshIo, MeditRoundTripIsExact) {
  const test::TempDir tmp("softdrone_mesh_io_medit");
  const fs::path& dir = tmp.path();
  write_medit(dir / "box.mesh", marked_box());
  FingerMesh back = read_medit(dir / "box.mesh");
  // MEDIT has no tendon names: side and lateral follow the standard order (k = 0 -> flexor 0,
  // k = 1 -> flexor 1), so the box's second tendon reads back as flexor 1.
  FingerMesh expected = marked_box();
  expected.tendons[1].side = TendonSide::flexor;
  expect_same(expected, back);
  write_medit(dir / "finger.mesh", test::design2_mesh());
  expect_same(test::design2_mesh(), read_mesh_file(dir / "finger.mesh"));
}

TEST(MeshIo, Hdf5RoundTripIsExact) {
  const test::TempDir tmp("softdrone_mesh_io_h5");
  const fs::path& dir = tmp.path();
  write_finger_mesh_h5(dir / "mesh.h5", test::design2_mesh());
  Hdf5File file(dir / "mesh.h5", Hdf5File::Mode::read);
  expect_same(test::design2_mesh(), read_finger_mesh(file));
  EXPECT_EQ(file.read_matrix("mesh/nodes").cols(), 3);
  EXPECT_EQ(file.read_int_matrix("mesh/tets").cols(), 4);
}

TEST(MeshIo, ReadsGmsh22WithMarkersAndReordersInvertedTets) {
  const test::TempDir tmp("softdrone_mesh_io_msh22");
  const fs::path& dir = tmp.path();
  // Two tets sharing a face; the second is listed inverted. Node tags are not contiguous.
  std::ofstream(dir / "two.msh") << R"($MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
3
0 2 "pins"
1 4 "tendon_0_flexor_1"
3 1 "finger"
$EndPhysicalNames
$Nodes
5
10 0 0 0
20 1 0 0
30 0 1 0
40 0 0 1
50 1 1 1
$EndNodes
$Elements
6
1 4 2 1 1 10 20 30 40
2 4 2 1 1 20 40 30 50
3 15 2 2 2 10
4 15 2 2 2 30
5 1 2 4 3 50 20
6 1 2 4 3 20 10
$EndElements
)";
  const FingerMesh m = read_msh(dir / "two.msh");
  ASSERT_EQ(m.mesh.nodes.rows(), 5);
  ASSERT_EQ(m.mesh.tets.rows(), 2);
  EXPECT_GT(tet_signed_volume6(m.mesh, 0), 0.0);
  EXPECT_GT(tet_signed_volume6(m.mesh, 1), 0.0);  // reordered
  EXPECT_EQ(m.pins, (std::vector<int>{0, 2}));
  ASSERT_EQ(m.tendons.size(), 1u);
  EXPECT_EQ(m.tendons[0].side, TendonSide::flexor);
  EXPECT_EQ(m.tendons[0].lateral, 1);
  EXPECT_EQ(m.tendons[0].nodes, (std::vector<int>{4, 1, 0}));
}

void expect_rejected(const fs::path& file, const std::string& line, const std::string& words) {
  try {
    read_mesh_file(file);
    FAIL() << file;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find(line), std::string::npos) << what;
    EXPECT_NE(what.find(words), std::string::npos) << what;
  }
}

TEST(MeshIo, MalformedFilesNameTheFileAndLine) {
  expect_rejected(test::kMeshData / "wrong_count.msh", "line 5", "declares 5 nodes");
  expect_rejected(test::kMeshData / "bad_index.msh", "line 19", "node 99");
  expect_rejected(test::kMeshData / "hexahedron.msh", "line 17", "hexahedron");
  expect_rejected(test::kMeshData / "wrong_count.mesh", "line 12", "is a count wrong");
  expect_rejected(test::kMeshData / "bad_index.mesh", "line 11", "out of range");
  expect_rejected(test::kMeshData / "hexahedron.mesh", "line 13", "Hexahedra");
}

TEST(MeshIo, DegenerateTetIsRejected) {
  const test::TempDir tmp("softdrone_mesh_io_flat");
  const fs::path& dir = tmp.path();
  std::ofstream(dir / "flat.mesh") << "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n"
                                      "0 0 0 0\n1 0 0 0\n0 1 0 0\n1 1 0 0\nTetrahedra\n1\n"
                                      "1 2 3 4 1\nEnd\n";
  try {
    read_mesh_file(dir / "flat.mesh");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tet 0: degenerate"), std::string::npos) << e.what();
  }
}

TEST(MeshIo, VtuGridMarksPinsTipsAndTendons) {
  const FingerMesh m = marked_box();
  const VtuGrid g = finger_mesh_grid(m);
  EXPECT_EQ(g.point_data.at("pin").sum(), static_cast<double>(m.pins.size()));
  EXPECT_EQ(g.point_data.at("fingertip")(3, 0), 1.0);
  EXPECT_EQ(g.point_data.at("tendon")(13, 0), 2.0);
  EXPECT_EQ(g.point_data.at("tendon_order")(13, 0), 2.0);
  EXPECT_EQ(g.point_data.at("tendon_order")(5, 0), -1.0);
}
}  // namespace
}  // namespace softdrone
