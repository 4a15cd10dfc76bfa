// The linear-to-10-node tet upgrade: vertices keep their indices, one node per unique edge at
// its exact midpoint, VTK_QUADRATIC_TETRA local order, conforming, deterministic; node sets
// (pins) gain the edge nodes whose two ends they contain.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <utility>

#include "softdrone/mesh/quadratic_tet_mesh.hpp"
#include "softdrone/mesh/structured_box_mesh.hpp"

namespace softdrone {
namespace {

TEST(QuadraticTetMesh, OneNodePerUniqueEdgeAtItsMidpointAfterTheUnchangedVertices) {
  const TetMesh linear = structured_box_mesh({0.05, 0.02, 0.03}, {5, 2, 3});
  const QuadraticTetMesh q = quadratic_tet_mesh(linear);
  std::set<std::pair<int, int>> edges;
  for (Eigen::Index t = 0; t < linear.tets.rows(); ++t)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        edges.insert(std::minmax(linear.tets(t, a), linear.tets(t, b)));
  const Eigen::Index n = linear.nodes.rows();
  EXPECT_EQ(q.num_vertices, n);
  ASSERT_EQ(q.nodes.rows(), n + static_cast<Eigen::Index>(edges.size()));
  ASSERT_EQ(q.edges.rows(), static_cast<Eigen::Index>(edges.size()));
  EXPECT_EQ(q.nodes.topRows(n), linear.nodes);  // vertices first, same indices, bitwise
  ASSERT_EQ(q.tets.rows(), linear.tets.rows());
  ASSERT_EQ(q.tets.cols(), 10);
  EXPECT_EQ(q.tets.leftCols(4), linear.tets);
  // VTK_QUADRATIC_TETRA: columns 4..9 are the midpoints of (0,1) (1,2) (2,0) (0,3) (1,3) (2,3).
  const int vtk[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  std::map<std::pair<int, int>, int> node_of_edge;
  for (Eigen::Index t = 0; t < q.tets.rows(); ++t)
    for (int k = 0; k < 6; ++k) {
      const int u = q.tets(t, vtk[k][0]), v = q.tets(t, vtk[k][1]), m = q.tets(t, 4 + k);
      ASSERT_GE(m, n);
      // Exact: (a + b) / 2 in floating point, as computed by hand here.
      EXPECT_EQ(q.nodes.row(m), (0.5 * (q.nodes.row(u) + q.nodes.row(v))).eval());
      EXPECT_EQ(std::minmax(q.edges(m - n, 0), q.edges(m - n, 1)), std::minmax(u, v));
      EXPECT_LT(q.edges(m - n, 0), q.edges(m - n, 1));
      // Conforming: every tet sharing the edge uses the same node.
      const auto [it, inserted] = node_of_edge.emplace(std::minmax(u, v), m);
      if (!inserted) {
        EXPECT_EQ(it->second, m);
      }
    }
  EXPECT_EQ(node_of_edge.size(), edges.size());
  // Deterministic.
  const QuadraticTetMesh again = quadratic_tet_mesh(linear);
  EXPECT_EQ(again.tets, q.tets);
  EXPECT_EQ(again.nodes, q.nodes);
}

TEST(QuadraticTetMesh, NodeSetsGainTheEdgeNodesOfTheirEdges) {
  const Eigen::Vector3d size(0.05, 0.02, 0.03);
  const TetMesh linear = structured_box_mesh(size, {5, 2, 3});
  const QuadraticTetMesh q = quadratic_tet_mesh(linear);
  std::vector<int> face;  // the mounting face x = 0
  for (int i = 0; i < q.num_vertices; ++i)
    if (linear.nodes(i, 0) == 0.0) face.push_back(i);
  const std::vector<int> pinned = with_edge_nodes(q, face);
  // Exactly every 10-node mesh node on the face x = 0.
  std::vector<int> expected;
  for (Eigen::Index i = 0; i < q.nodes.rows(); ++i)
    if (q.nodes(i, 0) == 0.0) expected.push_back(static_cast<int>(i));
  EXPECT_EQ(pinned, expected);
  EXPECT_EQ(face.size(), 12u);
  // 12 vertices + 17 grid edges + 6 diagonals (one per square of the 2 x 3 face).
  EXPECT_EQ(pinned.size(), 35u);
  // A set with no edge inside gains nothing; a bad index is refused.
  EXPECT_EQ(with_edge_nodes(q, {0}), std::vector<int>{0});
  EXPECT_THROW(with_edge_nodes(q, {q.num_vertices}), std::exception);
}

}  // namespace
}  // namespace softdrone
