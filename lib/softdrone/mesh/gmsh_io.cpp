// Gmsh 2.2 / 4.1 ASCII (.msh): physical groups "finger" (tets), "pins", "fingertips" (points)
// and one line group per tendon (mesh_io.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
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

const char* element_name(long long type) {
  switch (type) {
    case 3:
      return "a quadrangle";
    case 5:
      return "a hexahedron";
    case 6:
      return "a prism";
    case 7:
      return "a pyramid";
    case 8:
      return "a 3-node line";
    case 9:
      return "a 6-node triangle";
    case 11:
      return "a 10-node tetrahedron";
    default:
      return "an unsupported element";
  }
}

// Adds one element of TYPE with NODE_TOKENS (tokens[first..]) to the mesh or the markers.
void add_element(LineReader& r, const NodeTable& nodes, long long type,
                 const std::vector<std::string>& tokens, std::size_t first,
                 const std::vector<std::string>& groups, std::vector<std::array<int, 4>>& tets,
                 MarkerGroups& markers) {
  std::size_t count = 0;
  switch (type) {
    case 4:
      count = 4;
      break;
    case 2:
      count = 3;
      break;
    case 1:
      count = 2;
      break;
    case 15:
      count = 1;
      break;
    default:
      r.fail("element type " + std::to_string(type) + " (" + element_name(type) +
             ") is not supported: the mesh must consist of 4-node tetrahedra (type 4)");
  }
  if (tokens.size() != first + count) {
    r.fail("element of type " + std::to_string(type) + " needs " + std::to_string(count) +
           " node tags, got " + std::to_string(tokens.size() - std::min(first, tokens.size())));
  }
  std::array<int, 4> n{};
  for (std::size_t k = 0; k < count; ++k) {
    n[k] = nodes.at(r, r.integer(tokens[first + k], "node tag"), "element " + tokens[0]);
  }
  if (type == 4) {
    tets.push_back(n);
    return;
  }
  for (const std::string& group : groups) {
    if (type == 15) markers.points[group].push_back(n[0]);
    if (type == 1) markers.lines[group].push_back({n[0], n[1]});
    markers.first_line.emplace(group, r.line());
  }
}

void skip_section(LineReader& r, const std::string& name) {
  std::vector<std::string> tokens;
  const std::string end = "$End" + name.substr(1);
  while (r.next(tokens)) {
    if (tokens[0] == end) return;
  }
  r.fail("section " + name + " has no " + end);
}

void expect_end(LineReader& r, const std::string& end) {
  const auto tokens = r.expect(end);
  if (tokens[0] != end) r.fail("expected " + end + " (is a count wrong?), got '" + tokens[0] + "'");
}

// A Gmsh 2.2 / 4.1 ASCII file read section by section into nodes, tets and marker groups.
class GmshReader {
 public:
  explicit GmshReader(const fs::path& path) : m_path(path), m_r(path) {}

  FingerMesh read() {
    std::vector<std::string> tokens;
    while (m_r.next(tokens)) {
      const std::string section = tokens[0];
      if (section == "$MeshFormat") {
        read_format();
      } else if (m_version == 0) {
        m_r.fail("the file must start with $MeshFormat");
      } else if (section == "$PhysicalNames") {
        read_physical_names();
      } else if (section == "$Entities" && m_version == 4) {
        read_entities();
      } else if (section == "$Nodes") {
        m_version == 2 ? read_nodes_v2() : read_nodes_v4();
        m_have_nodes = true;
        expect_end(m_r, "$EndNodes");
      } else if (section == "$Elements") {
        if (!m_have_nodes) m_r.fail("$Elements before $Nodes");
        m_version == 2 ? read_elements_v2() : read_elements_v4();
        m_have_elements = true;
        expect_end(m_r, "$EndElements");
      } else if (section[0] == '$') {
        skip_section(m_r, section);
      } else {
        m_r.fail("expected a section ($Nodes, $Elements, ...), got '" + section + "'");
      }
    }
    if (m_version == 0) throw InputError(m_path, "", "not a Gmsh file: no $MeshFormat section");
    if (!m_have_nodes || !m_have_elements)
      throw InputError(m_path, "", "the file needs $Nodes and $Elements");
    return assemble(m_path, m_nodes, m_tets, m_markers);
  }

 private:
  void read_format() {
    const auto f = m_r.expect("the mesh format", 3);
    if (f[0] == "2.2" || f[0] == "2.1" || f[0] == "2") {
      m_version = 2;
    } else if (f[0] == "4.1") {
      m_version = 4;
    } else {
      m_r.fail("mesh format version " + f[0] + " is not supported; allowed 2.2 or 4.1 (ASCII)");
    }
    if (f[1] != "0") m_r.fail("binary .msh files are not supported; save as ASCII");
    expect_end(m_r, "$EndMeshFormat");
  }

  void read_physical_names() {
    const long long n = m_r.count(m_r.expect("the physical name count")[0], "physical name count");
    for (long long i = 0; i < n; ++i) {
      const auto p = m_r.expect("a physical name", 3);
      std::string name = p[2];
      for (std::size_t k = 3; k < p.size(); ++k) name += " " + p[k];
      if (name.size() >= 2 && name.front() == '"' && name.back() == '"')
        name = name.substr(1, name.size() - 2);
      m_markers.names[{static_cast<int>(m_r.integer(p[0], "physical dimension")),
                       m_r.integer(p[1], "physical tag")}] = name;
    }
    expect_end(m_r, "$EndPhysicalNames");
  }

  // 4.1: the physical groups of each entity (its elements inherit them).
  void read_entities() {
    const auto c = m_r.expect("the entity counts", 4);
    for (int dim = 0; dim < 4; ++dim) {
      const long long n = m_r.count(c[static_cast<std::size_t>(dim)], "entity count");
      for (long long i = 0; i < n; ++i) {
        const auto e = m_r.expect("an entity", dim == 0 ? 5 : 8);
        const std::size_t at = dim == 0 ? 4 : 7;
        const long long count = m_r.count(e[at], "physical tag count");
        if (e.size() < at + 1 + static_cast<std::size_t>(count))
          m_r.fail("entity has too few physical tags");
        auto& groups = m_entity_groups[{dim, m_r.integer(e[0], "entity tag")}];
        for (long long k = 0; k < count; ++k)
          groups.push_back(
              std::abs(m_r.integer(e[at + 1 + static_cast<std::size_t>(k)], "physical tag")));
      }
    }
    expect_end(m_r, "$EndEntities");
  }

  void read_nodes_v2() {
    const long long n = m_r.count(m_r.expect("the node count")[0], "node count");
    for (long long i = 0; i < n; ++i) {
      const auto p = m_r.expect("a node (tag x y z)", 4);
      if (p.size() != 4) m_r.fail("a node line must hold tag x y z");
      m_nodes.add(m_r, m_r.integer(p[0], "node tag"),
                  {m_r.number(p[1], "x"), m_r.number(p[2], "y"), m_r.number(p[3], "z")});
    }
  }

  void read_nodes_v4() {
    const auto h = m_r.expect("the node header (blocks nodes min max)", 4);
    const int header_line = m_r.line();
    const long long blocks = m_r.count(h[0], "node block count");
    const long long total = m_r.count(h[1], "node count");
    for (long long b = 0; b < blocks; ++b) {
      const auto bh = m_r.expect("a node block header", 4);
      const bool parametric = bh[2] != "0";
      const long long n = m_r.count(bh[3], "nodes in block");
      std::vector<long long> tags;
      for (long long i = 0; i < n; ++i)
        tags.push_back(m_r.integer(m_r.expect("a node tag")[0], "node tag"));
      for (long long i = 0; i < n; ++i) {
        const auto p = m_r.expect("node coordinates", 3);
        if (!parametric && p.size() != 3)
          m_r.fail("node coordinates must be x y z (is a count wrong?)");
        m_nodes.add(m_r, tags[static_cast<std::size_t>(i)],
                    {m_r.number(p[0], "x"), m_r.number(p[1], "y"), m_r.number(p[2], "z")});
      }
    }
    if (static_cast<long long>(m_nodes.points.size()) != total)
      m_r.fail_at(header_line, "$Nodes declares " + std::to_string(total) +
                                   " nodes but its blocks hold " +
                                   std::to_string(m_nodes.points.size()));
  }

  void read_elements_v2() {
    const long long n = m_r.count(m_r.expect("the element count")[0], "element count");
    for (long long i = 0; i < n; ++i) {
      const auto e = m_r.expect("an element (tag type ntags tags... nodes...)", 3);
      const long long type = m_r.integer(e[1], "element type");
      const long long ntags = m_r.count(e[2], "tag count");
      if (e.size() < 3 + static_cast<std::size_t>(ntags))
        m_r.fail("element has fewer tags than it declares");
      std::vector<long long> physical;
      if (ntags > 0) physical.push_back(m_r.integer(e[3], "physical tag"));
      const int dim = type == 15 ? 0 : type == 1 ? 1 : type == 2 ? 2 : 3;
      add_element(m_r, m_nodes, type, e, 3 + static_cast<std::size_t>(ntags),
                  group_names(dim, physical), m_tets, m_markers);
    }
  }

  void read_elements_v4() {
    const auto h = m_r.expect("the element header (blocks elements min max)", 4);
    const int header_line = m_r.line();
    const long long blocks = m_r.count(h[0], "element block count");
    const long long total = m_r.count(h[1], "element count");
    long long seen = 0;
    for (long long b = 0; b < blocks; ++b) {
      const auto bh = m_r.expect("an element block header (dim entity type count)", 4);
      const int dim = static_cast<int>(m_r.integer(bh[0], "entity dimension"));
      const long long entity = m_r.integer(bh[1], "entity tag");
      const long long type = m_r.integer(bh[2], "element type");
      const long long n = m_r.count(bh[3], "elements in block");
      const auto it = m_entity_groups.find({dim, entity});
      const auto names =
          it == m_entity_groups.end() ? std::vector<std::string>{} : group_names(dim, it->second);
      for (long long i = 0; i < n; ++i)
        add_element(m_r, m_nodes, type, m_r.expect("an element"), 1, names, m_tets, m_markers);
      seen += n;
    }
    if (seen != total)
      m_r.fail_at(header_line, "$Elements declares " + std::to_string(total) +
                                   " elements but its blocks hold " + std::to_string(seen));
  }

  // The names of the physical groups PHYSICALS of dimension DIM (unnamed ones are dropped).
  std::vector<std::string> group_names(int dim, const std::vector<long long>& physicals) const {
    std::vector<std::string> names;
    for (long long p : physicals) {
      auto it = m_markers.names.find({dim, p});
      if (it != m_markers.names.end()) names.push_back(it->second);
    }
    return names;
  }

  fs::path m_path;
  LineReader m_r;
  int m_version = 0;  // 2 or 4
  NodeTable m_nodes;
  std::vector<std::array<int, 4>> m_tets;
  MarkerGroups m_markers;
  std::map<std::pair<int, long long>, std::vector<long long>> m_entity_groups;  // 4.1
  bool m_have_nodes = false, m_have_elements = false;
};

}  // namespace

void write_msh(const fs::path& path, const FingerMesh& m) {
  std::ostringstream out;
  const Eigen::Index nn = m.mesh.nodes.rows(), nt = m.mesh.tets.rows();
  out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  // Physical groups: 1 finger (3D), 2 pins, 3 fingertips (0D), 4 + k tendon k (1D).
  const int tendon_count = static_cast<int>(m.tendons.size());
  out << "$PhysicalNames\n"
      << 3 + tendon_count << "\n3 1 \"finger\"\n0 2 \"pins\"\n0 3 \"fingertips\"\n";
  for (int k = 0; k < tendon_count; ++k) {
    out << "1 " << 4 + k << " \"" << tendon_group_name(k, m.tendons[static_cast<std::size_t>(k)])
        << "\"\n";
  }
  out << "$EndPhysicalNames\n";
  // Entities: one point entity per marked node (pins, then fingertips), one curve per tendon.
  std::vector<std::pair<int, int>> points;  // (node, physical tag)
  for (int n : m.pins) points.emplace_back(n, 2);
  for (int n : m.fingertips) points.emplace_back(n, 3);
  const Eigen::Vector3d lo = m.mesh.nodes.colwise().minCoeff(),
                        hi = m.mesh.nodes.colwise().maxCoeff();
  out << "$Entities\n" << points.size() << ' ' << tendon_count << " 0 1\n";
  for (std::size_t p = 0; p < points.size(); ++p) {
    out << p + 1 << ' ' << format_point(m.mesh.nodes.row(points[p].first)) << " 1 "
        << points[p].second << '\n';
  }
  for (int k = 0; k < tendon_count; ++k) {
    Eigen::Vector3d a = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d b = -a;
    for (int n : m.tendons[static_cast<std::size_t>(k)].nodes) {
      a = a.cwiseMin(Eigen::Vector3d(m.mesh.nodes.row(n)));
      b = b.cwiseMax(Eigen::Vector3d(m.mesh.nodes.row(n)));
    }
    out << k + 1 << ' ' << format_point(a) << ' ' << format_point(b) << " 1 " << 4 + k << " 0\n";
  }
  out << "1 " << format_point(lo) << ' ' << format_point(hi) << " 1 1 0\n$EndEntities\n";
  out << "$Nodes\n1 " << nn << " 1 " << nn << "\n3 1 0 " << nn << '\n';
  for (Eigen::Index n = 0; n < nn; ++n) out << n + 1 << '\n';
  for (Eigen::Index n = 0; n < nn; ++n) out << format_point(m.mesh.nodes.row(n)) << '\n';
  out << "$EndNodes\n";
  std::size_t lines = 0;
  for (const auto& t : m.tendons) lines += t.nodes.empty() ? 0 : t.nodes.size() - 1;
  const std::size_t elements = static_cast<std::size_t>(nt) + points.size() + lines;
  out << "$Elements\n"
      << 1 + points.size() + m.tendons.size() << ' ' << elements << " 1 " << elements << '\n';
  std::size_t tag = 1;
  out << "3 1 4 " << nt << '\n';
  for (Eigen::Index t = 0; t < nt; ++t, ++tag) {
    out << tag;
    for (int k = 0; k < 4; ++k) out << ' ' << m.mesh.tets(t, k) + 1;
    out << '\n';
  }
  for (std::size_t p = 0; p < points.size(); ++p, ++tag) {
    out << "0 " << p + 1 << " 15 1\n" << tag << ' ' << points[p].first + 1 << '\n';
  }
  for (int k = 0; k < tendon_count; ++k) {
    const auto& nodes = m.tendons[static_cast<std::size_t>(k)].nodes;
    out << "1 " << k + 1 << " 1 " << (nodes.empty() ? 0 : nodes.size() - 1) << '\n';
    for (std::size_t i = 0; i + 1 < nodes.size(); ++i, ++tag) {
      out << tag << ' ' << nodes[i] + 1 << ' ' << nodes[i + 1] + 1 << '\n';
    }
  }
  out << "$EndElements\n";
  write_text_atomically(path, out.str());
}

FingerMesh read_msh(const fs::path& path) {
  return GmshReader(path).read();
}

}  // namespace softdrone
