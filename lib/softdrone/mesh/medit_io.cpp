// MEDIT ASCII (.mesh): vertex reference bits 1 pin, 2 fingertip; tendon k is the chain of
// "Edges" with reference k + 1 (mesh_io.hpp).
#include <array>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "softdrone/io/atomic_file.hpp"
#include "softdrone/mesh/mesh_io.hpp"
#include "softdrone/mesh/mesh_text_reader.hpp"

namespace softdrone {
namespace {
using namespace mesh_text;

FingerMesh read_medit_impl(const fs::path& path) {
  LineReader r(path);
  std::vector<std::string> tokens;
  NodeTable nodes;
  std::vector<int> refs;
  std::vector<std::array<int, 4>> tets;
  std::map<int, std::vector<std::array<int, 2>>> edges;
  int edges_line = 0;
  bool ended = false;
  auto read_count = [&](const std::vector<std::string>& t, const std::string& what) {
    return r.count(t.size() > 1 ? t[1] : r.expect(what)[0], what);
  };
  auto vertex = [&](const std::string& token) {
    const long long v = r.integer(token, "vertex index");
    if (v < 1 || v > static_cast<long long>(nodes.points.size())) {
      r.fail("vertex index " + token + " is out of range [1, " +
             std::to_string(nodes.points.size()) + "]");
    }
    return static_cast<int>(v - 1);
  };
  if (!r.next(tokens) || tokens[0] != "MeshVersionFormatted") {
    r.fail("a MEDIT file starts with MeshVersionFormatted");
  }
  while (r.next(tokens)) {
    const std::string& key = tokens[0];
    if (key == "Dimension") {
      const long long dim = read_count(tokens, "the dimension");
      if (dim != 3) r.fail("Dimension must be 3, got " + std::to_string(dim));
    } else if (key == "Vertices") {
      const long long n = read_count(tokens, "the vertex count");
      for (long long i = 0; i < n; ++i) {
        const auto p = r.expect("a vertex (x y z ref)", 4);
        if (p.size() != 4) r.fail("a vertex line must hold x y z ref (is the count wrong?)");
        nodes.add(r, i + 1, {r.number(p[0], "x"), r.number(p[1], "y"), r.number(p[2], "z")});
        refs.push_back(static_cast<int>(r.integer(p[3], "vertex reference")));
      }
    } else if (key == "Tetrahedra") {
      const long long n = read_count(tokens, "the tetrahedron count");
      for (long long i = 0; i < n; ++i) {
        const auto t = r.expect("a tetrahedron (a b c d ref)", 5);
        if (t.size() != 5) r.fail("a tetrahedron line must hold a b c d ref (is the count wrong?)");
        tets.push_back({vertex(t[0]), vertex(t[1]), vertex(t[2]), vertex(t[3])});
      }
    } else if (key == "Edges") {
      const long long n = read_count(tokens, "the edge count");
      edges_line = r.line();
      for (long long i = 0; i < n; ++i) {
        const auto e = r.expect("an edge (a b ref)", 3);
        if (e.size() != 3) r.fail("an edge line must hold a b ref (is the count wrong?)");
        const int ref = static_cast<int>(r.integer(e[2], "edge reference"));
        if (ref > 0) edges[ref].push_back({vertex(e[0]), vertex(e[1])});
      }
    } else if (key == "Triangles" || key == "Corners" || key == "Ridges" ||
               key == "RequiredVertices" || key == "RequiredEdges") {
      const long long n = read_count(tokens, "the " + key + " count");
      for (long long i = 0; i < n; ++i) (void)r.expect(key);
    } else if (key == "Hexahedra" || key == "Prisms" || key == "Pyramids" ||
               key == "Quadrilaterals") {
      r.fail(key + " are not supported: the mesh must consist of tetrahedra");
    } else if (key == "End") {
      ended = true;
      break;
    } else {
      r.fail("unknown MEDIT keyword '" + key + "'");
    }
  }
  if (!ended) r.fail("missing End (is a count wrong?)");
  MarkerGroups markers;
  for (std::size_t v = 0; v < refs.size(); ++v) {
    if (refs[v] & 1) markers.points["pins"].push_back(static_cast<int>(v));
    if (refs[v] & 2) markers.points["fingertips"].push_back(static_cast<int>(v));
  }
  for (const auto& [ref, segments] : edges) {
    const int k = ref - 1;
    const std::string group = "tendon_" + std::to_string(k) + "_" +
                              (k % 4 < 2 ? "flexor" : "extensor") + "_" + std::to_string(k % 2);
    markers.lines[group] = segments;
    markers.first_line[group] = edges_line;
  }
  return assemble(path, nodes, tets, markers);
}

}  // namespace

void write_medit(const fs::path& path, const FingerMesh& m) {
  std::ostringstream out;
  const Eigen::Index nn = m.mesh.nodes.rows(), nt = m.mesh.tets.rows();
  std::vector<int> refs(static_cast<std::size_t>(nn), 0);
  for (int n : m.pins) refs[static_cast<std::size_t>(n)] |= 1;
  for (int n : m.fingertips) refs[static_cast<std::size_t>(n)] |= 2;
  out << "MeshVersionFormatted 2\nDimension 3\nVertices\n" << nn << '\n';
  for (Eigen::Index n = 0; n < nn; ++n) {
    out << format_point(m.mesh.nodes.row(n)) << ' ' << refs[static_cast<std::size_t>(n)] << '\n';
  }
  std::size_t lines = 0;
  for (const auto& t : m.tendons) lines += t.nodes.empty() ? 0 : t.nodes.size() - 1;
  out << "Edges\n" << lines << '\n';
  for (std::size_t k = 0; k < m.tendons.size(); ++k) {
    const auto& nodes = m.tendons[k].nodes;
    for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
      out << nodes[i] + 1 << ' ' << nodes[i + 1] + 1 << ' ' << k + 1 << '\n';
    }
  }
  out << "Tetrahedra\n" << nt << '\n';
  for (Eigen::Index t = 0; t < nt; ++t) {
    for (int k = 0; k < 4; ++k) out << m.mesh.tets(t, k) + 1 << ' ';
    out << "1\n";
  }
  out << "End\n";
  write_text_atomically(path, out.str());
}

FingerMesh read_medit(const fs::path& path) {
  return read_medit_impl(path);
}

}  // namespace softdrone
