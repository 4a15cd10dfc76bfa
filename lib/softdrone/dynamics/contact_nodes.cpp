#include "softdrone/dynamics/contact_nodes.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "softdrone/mesh/surface_topology.hpp"

namespace softdrone {

void PositionNodeMap::append(const std::vector<int>& nodes, int offset) {
  for (const int n : nodes) m_unknowns.push_back({offset + 3 * n, offset + 3 * n + 1, offset + 3 * n + 2});
}

std::vector<int> surface_nodes(const FemBody& body) {
  const TriMesh surface = boundary_surface(body.mesh);
  std::set<int> nodes;
  for (Eigen::Index f = 0; f < surface.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) nodes.insert(surface.faces(f, k));
  if (body.quadratic_tets.rows() > 0) {
    // The edge node of each corner pair, from the 10-node tets (VTK edge order).
    static constexpr int kEdges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
    std::map<std::pair<int, int>, int> edge_node;
    for (Eigen::Index t = 0; t < body.quadratic_tets.rows(); ++t)
      for (int k = 0; k < 6; ++k) {
        const int a = body.quadratic_tets(t, kEdges[k][0]), b = body.quadratic_tets(t, kEdges[k][1]);
        edge_node[{std::min(a, b), std::max(a, b)}] = body.quadratic_tets(t, 4 + k);
      }
    for (Eigen::Index f = 0; f < surface.faces.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = surface.faces(f, k), b = surface.faces(f, (k + 1) % 3);
        const auto it = edge_node.find({std::min(a, b), std::max(a, b)});
        if (it != edge_node.end()) nodes.insert(it->second);
      }
  }
  return {nodes.begin(), nodes.end()};
}

}  // namespace softdrone
