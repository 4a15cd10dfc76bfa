#include "softdrone/dynamics/contact_nodes.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "softdrone/mesh/surface_topology.hpp"

namespace softdrone {

void PositionNodeMap::append(const std::vector<int>& nodes, int offset) {
  for (const int n : nodes)
    m_unknowns.push_back({offset + 3 * n, offset + 3 * n + 1, offset + 3 * n + 2});
}

double PositionNodeMap::motion_bound(const Eigen::VectorXd& z, const Eigen::VectorXd& z_ref) const {
  double largest = 0.0;
  for (const std::vector<int>& u : m_unknowns)
    largest = std::max(largest, (z.segment<3>(u[0]) - z_ref.segment<3>(u[0])).squaredNorm());
  return std::sqrt(largest);
}

ReducedNodeMap::ReducedNodeMap(const std::vector<int>& nodes, const Eigen::VectorXd& rest,
                               const Eigen::MatrixXd& basis, int offset) {
  for (const int n : nodes) {
    m_rest.push_back(rest.segment<3>(3 * n));
    m_rows.push_back(basis.middleRows(3 * n, 3));
    m_rho = std::max(m_rho, m_rows.back().norm());
  }
  for (Eigen::Index k = 0; k < basis.cols(); ++k)
    m_unknowns.push_back(offset + static_cast<int>(k));
  set_frame(Eigen::Isometry3d::Identity());
}

void ReducedNodeMap::set_frame(const Eigen::Isometry3d& world_from_finger) {
  m_frame = world_from_finger;
  ++m_frame_version;
  m_jacobians.resize(m_rows.size());
  for (std::size_t i = 0; i < m_rows.size(); ++i) m_jacobians[i] = m_frame.linear() * m_rows[i];
}

Eigen::Vector3d ReducedNodeMap::position(int i, const Eigen::VectorXd& z) const {
  // Called per node in the contact loops: no temporary, and a coefficient-wise 3 by r product
  // (a general matrix-vector kernel per node cost more than the product).
  const std::size_t k = static_cast<std::size_t>(i);
  const auto q = z.segment(m_unknowns.front(), static_cast<Eigen::Index>(m_unknowns.size()));
  return m_frame * Eigen::Vector3d(m_rest[k] + m_rows[k].lazyProduct(q));
}

double ReducedNodeMap::motion_bound(const Eigen::VectorXd& z, const Eigen::VectorXd& z_ref) const {
  const auto first = m_unknowns.front();
  const auto r = static_cast<Eigen::Index>(m_unknowns.size());
  return m_rho * (z.segment(first, r) - z_ref.segment(first, r)).norm();
}

CombinedNodeMap::CombinedNodeMap(std::vector<const ContactNodeMap*> maps)
    : m_maps(std::move(maps)) {
  for (std::size_t m = 0; m < m_maps.size(); ++m)
    for (int j = 0; j < m_maps[m]->num_nodes(); ++j) m_index.emplace_back(static_cast<int>(m), j);
}

double CombinedNodeMap::motion_bound(const Eigen::VectorXd& z, const Eigen::VectorXd& z_ref) const {
  double largest = 0.0;
  for (const ContactNodeMap* m : m_maps) largest = std::max(largest, m->motion_bound(z, z_ref));
  return largest;
}

long CombinedNodeMap::frame_version() const {
  long sum = 0;  // each map's version only grows, so the sum changes with any of them
  for (const ContactNodeMap* m : m_maps) sum += m->frame_version();
  return sum;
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
        const int a = body.quadratic_tets(t, kEdges[k][0]),
                  b = body.quadratic_tets(t, kEdges[k][1]);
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
