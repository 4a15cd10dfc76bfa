#include "softdrone/mesh/quadratic_tet_mesh.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <unordered_map>

#include "softdrone/io/input_error.hpp"

namespace softdrone {

QuadraticTetMesh quadratic_tet_mesh(const TetMesh& linear) {
  const auto n = static_cast<int>(linear.nodes.rows());
  const Eigen::Index m = linear.tets.rows();
  if (linear.tets.cols() != 4 && m > 0)
    throw InputError("quadratic_tet_mesh: expected 4 nodes per tet, got " +
                     std::to_string(linear.tets.cols()));
  if (m > 0 && (linear.tets.minCoeff() < 0 || linear.tets.maxCoeff() >= n))
    throw InputError("quadratic_tet_mesh: tet node index outside [0, " + std::to_string(n) + ")");
  QuadraticTetMesh out;
  out.num_vertices = n;
  out.tets.resize(m, 10);
  std::unordered_map<std::uint64_t, int> edge_node;  // key: (smaller << 32) | larger
  edge_node.reserve(static_cast<std::size_t>(7 * m / 5 + n));
  std::vector<std::array<int, 2>> edges;
  for (Eigen::Index t = 0; t < m; ++t) {
    for (int a = 0; a < 4; ++a) out.tets(t, a) = linear.tets(t, a);
    for (int k = 0; k < 6; ++k) {
      int u = linear.tets(t, kQuadraticTetEdges[k][0]);
      int v = linear.tets(t, kQuadraticTetEdges[k][1]);
      if (u > v) std::swap(u, v);
      const std::uint64_t key =
          (static_cast<std::uint64_t>(u) << 32) | static_cast<std::uint32_t>(v);
      const auto [it, inserted] = edge_node.emplace(key, n + static_cast<int>(edges.size()));
      if (inserted) edges.push_back({u, v});
      out.tets(t, 4 + k) = it->second;
    }
  }
  const auto e = static_cast<Eigen::Index>(edges.size());
  out.edges.resize(e, 2);
  for (Eigen::Index k = 0; k < e; ++k) {
    out.edges(k, 0) = edges[static_cast<std::size_t>(k)][0];
    out.edges(k, 1) = edges[static_cast<std::size_t>(k)][1];
  }
  out.nodes = quadratic_nodes(out, linear.nodes);
  return out;
}

Eigen::MatrixXd quadratic_nodes(const QuadraticTetMesh& mesh, const Eigen::MatrixXd& vertices) {
  const Eigen::Index n = vertices.rows(), e = mesh.edges.rows();
  Eigen::MatrixXd nodes(n + e, 3);
  nodes.topRows(n) = vertices;
  for (Eigen::Index k = 0; k < e; ++k)
    nodes.row(n + k) = 0.5 * (vertices.row(mesh.edges(k, 0)) + vertices.row(mesh.edges(k, 1)));
  return nodes;
}

std::vector<int> with_edge_nodes(const QuadraticTetMesh& mesh, std::vector<int> vertices) {
  std::vector<char> in(static_cast<std::size_t>(mesh.num_vertices), 0);
  for (int v : vertices) {
    if (v < 0 || v >= mesh.num_vertices)
      throw InputError("with_edge_nodes: vertex " + std::to_string(v) + " outside [0, " +
                       std::to_string(mesh.num_vertices) + ")");
    in[static_cast<std::size_t>(v)] = 1;
  }
  for (Eigen::Index k = 0; k < mesh.edges.rows(); ++k)
    if (in[static_cast<std::size_t>(mesh.edges(k, 0))] &&
        in[static_cast<std::size_t>(mesh.edges(k, 1))])
      vertices.push_back(mesh.num_vertices + static_cast<int>(k));
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  return vertices;
}

}  // namespace softdrone
