#include "softdrone/mesh/surface_topology.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <map>
#include <set>
#include <utility>

namespace softdrone {

SurfaceTopology analyze_surface(const TriMesh& s) {
  SurfaceTopology r;
  r.faces = static_cast<int>(s.faces.rows());
  // Per undirected edge: number of faces, and the sum of +1 / -1 per traversal direction.
  std::map<std::pair<int, int>, std::pair<int, int>> edges;
  std::set<int> used;
  for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
    const int a = s.faces(f, 0), b = s.faces(f, 1), c = s.faces(f, 2);
    if (a == b || b == c || a == c) ++r.degenerate_faces;
    for (int k = 0; k < 3; ++k) {
      const int u = s.faces(f, k), v = s.faces(f, (k + 1) % 3);
      used.insert(u);
      auto& e = edges[{std::min(u, v), std::max(u, v)}];
      ++e.first;
      e.second += u < v ? 1 : -1;
    }
    const Eigen::Vector3d p0 = s.vertices.row(a), p1 = s.vertices.row(b), p2 = s.vertices.row(c);
    r.signed_volume += p0.dot(p1.cross(p2)) / 6.0;
  }
  r.vertices = static_cast<int>(used.size());
  r.edges = static_cast<int>(edges.size());
  for (const auto& [key, e] : edges) {
    if (e.first == 1) ++r.boundary_edges;
    if (e.first > 2) ++r.non_manifold_edges;
    if (e.first == 2 && e.second != 0) ++r.misoriented_edges;
  }
  return r;
}

TriMesh boundary_surface(const TetMesh& mesh) {
  // Faces of a positively oriented tet (0,1,2,3), each counter-clockwise seen from outside.
  static constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  std::map<std::array<int, 3>, std::pair<int, std::array<int, 3>>> count;
  for (Eigen::Index t = 0; t < mesh.tets.rows(); ++t) {
    for (const auto& face : kFaces) {
      std::array<int, 3> f = {mesh.tets(t, face[0]), mesh.tets(t, face[1]), mesh.tets(t, face[2])};
      std::array<int, 3> key = f;
      std::sort(key.begin(), key.end());
      auto& entry = count[key];
      ++entry.first;
      entry.second = f;
    }
  }
  std::vector<std::array<int, 3>> faces;
  for (const auto& [key, entry] : count) {
    if (entry.first == 1) faces.push_back(entry.second);
  }
  TriMesh out;
  out.vertices = mesh.nodes;
  out.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      out.faces(static_cast<Eigen::Index>(f), k) = faces[f][static_cast<std::size_t>(k)];
    }
  }
  return out;
}

}  // namespace softdrone
