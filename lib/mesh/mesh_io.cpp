#include "mesh/mesh_io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/input_error.hpp"

namespace softdrone {
namespace {
namespace fs = std::filesystem;

const char* side_name(TendonSide side) {
  return side == TendonSide::flexor ? "flexor" : "extensor";
}

std::string tendon_group_name(int k, const MeshedTendon& t) {
  return "tendon_" + std::to_string(k) + "_" + side_name(t.side) + "_" + std::to_string(t.lateral);
}

// Line-oriented tokenizer that knows the file and line for error messages.
class LineReader {
 public:
  explicit LineReader(const fs::path& path) : m_path(path), m_in(path) {
    if (!m_in) throw InputError(path, "", "cannot open the mesh file");
  }
  // The next non-blank line not starting with '#', split on white space; false at the end.
  bool next(std::vector<std::string>& tokens) {
    std::string line;
    while (std::getline(m_in, line)) {
      ++m_line;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      std::istringstream split(line);
      tokens.clear();
      for (std::string token; split >> token;) tokens.push_back(token);
      if (!tokens.empty() && tokens[0][0] != '#') return true;
    }
    return false;
  }
  std::vector<std::string> expect(const std::string& what, std::size_t min_tokens = 1) {
    std::vector<std::string> tokens;
    if (!next(tokens)) fail("unexpected end of file while reading " + what);
    if (tokens.size() < min_tokens) {
      fail("expected at least " + std::to_string(min_tokens) + " values for " + what + ", got " +
           std::to_string(tokens.size()) + " (is a count wrong?)");
    }
    return tokens;
  }
  long long integer(const std::string& token, const std::string& what) const {
    long long value = 0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc() || end != token.data() + token.size()) {
      fail(what + " must be an integer, got '" + token + "'");
    }
    return value;
  }
  long long count(const std::string& token, const std::string& what) const {
    const long long value = integer(token, what);
    if (value < 0) fail(what + " must not be negative, got " + token);
    return value;
  }
  double number(const std::string& token, const std::string& what) const {
    try {
      std::size_t used = 0;
      const double value = std::stod(token, &used);
      if (used != token.size() || !std::isfinite(value)) throw std::invalid_argument(token);
      return value;
    } catch (const std::exception&) {
      fail(what + " must be a finite number, got '" + token + "'");
    }
  }
  [[noreturn]] void fail(const std::string& message) const { fail_at(m_line, message); }
  [[noreturn]] void fail_at(int line, const std::string& message) const {
    throw InputError(m_path, "line " + std::to_string(line), message);
  }
  int line() const { return m_line; }
  const fs::path& path() const { return m_path; }

 private:
  fs::path m_path;
  std::ifstream m_in;
  int m_line = 0;
};

// Nodes collected in file order with their tags.
struct NodeTable {
  std::vector<Eigen::Vector3d> points;
  std::unordered_map<long long, int> index;
  void add(LineReader& r, long long tag, const Eigen::Vector3d& p) {
    if (!index.emplace(tag, static_cast<int>(points.size())).second) {
      r.fail("node tag " + std::to_string(tag) + " appears twice");
    }
    points.push_back(p);
  }
  int at(LineReader& r, long long tag, const std::string& element) const {
    const auto it = index.find(tag);
    if (it == index.end()) {
      r.fail(element + " references node " + std::to_string(tag) + ", which is not in $Nodes");
    }
    return it->second;
  }
};

// Marker elements of the named physical groups, before they become FingerMesh fields.
struct MarkerGroups {
  std::map<std::pair<int, long long>, std::string> names;  // (dim, physical tag) -> name
  std::map<std::string, std::vector<int>> points;          // group -> node per point element
  std::map<std::string, std::vector<std::array<int, 2>>> lines;
  std::map<std::string, int> first_line;  // file line of each group's first element
};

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

std::vector<int> chain(const fs::path& file, const std::string& group, int line,
                       const std::vector<std::array<int, 2>>& segments) {
  std::vector<int> nodes = {segments.front()[0]};
  for (const auto& s : segments) {
    if (s[0] != nodes.back()) {
      throw InputError(file, "line " + std::to_string(line),
                       "the line elements of group \"" + group +
                           "\" do not chain from the tip to the base (each line must start "
                           "where the previous one ended)");
    }
    nodes.push_back(s[1]);
  }
  return nodes;
}

FingerMesh assemble(const fs::path& file, const NodeTable& nodes,
                    const std::vector<std::array<int, 4>>& tets, const MarkerGroups& markers) {
  FingerMesh out;
  if (tets.empty()) throw InputError(file, "", "the mesh has no tetrahedra");
  out.mesh.nodes.resize(static_cast<Eigen::Index>(nodes.points.size()), 3);
  for (std::size_t n = 0; n < nodes.points.size(); ++n) {
    out.mesh.nodes.row(static_cast<Eigen::Index>(n)) = nodes.points[n].transpose();
  }
  out.mesh.tets.resize(static_cast<Eigen::Index>(tets.size()), 4);
  for (std::size_t t = 0; t < tets.size(); ++t) {
    for (int k = 0; k < 4; ++k) {
      out.mesh.tets(static_cast<Eigen::Index>(t), k) = tets[t][static_cast<std::size_t>(k)];
    }
  }
  check_and_orient(out.mesh, file);
  if (auto it = markers.points.find("pins"); it != markers.points.end()) out.pins = it->second;
  if (auto it = markers.points.find("fingertips"); it != markers.points.end()) {
    out.fingertips = it->second;
  }
  // Tendon groups "tendon_<k>_<side>_<lateral>", in k order.
  std::map<int, MeshedTendon> tendons;
  for (const auto& [group, segments] : markers.lines) {
    if (group.rfind("tendon_", 0) != 0) continue;
    std::istringstream parts(group.substr(7));
    std::string k_text, side, lateral_text;
    std::getline(parts, k_text, '_');
    std::getline(parts, side, '_');
    std::getline(parts, lateral_text);
    const int line = markers.first_line.at(group);
    if ((side != "flexor" && side != "extensor") || (lateral_text != "0" && lateral_text != "1") ||
        k_text.empty() || !std::all_of(k_text.begin(), k_text.end(), ::isdigit)) {
      throw InputError(
          file, "line " + std::to_string(line),
          "tendon group \"" + group + "\" must be named tendon_<k>_<flexor|extensor>_<0|1>");
    }
    MeshedTendon t{side == "flexor" ? TendonSide::flexor : TendonSide::extensor,
                   lateral_text == "1" ? 1 : 0, chain(file, group, line, segments)};
    if (!tendons.emplace(std::stoi(k_text), std::move(t)).second) {
      throw InputError(file, "line " + std::to_string(line),
                       "tendon " + k_text + " is given twice");
    }
  }
  int expected = 0;
  for (auto& [k, t] : tendons) {
    if (k != expected++) {
      throw InputError(file, "", "tendon groups must be numbered 0, 1, 2, ... without gaps");
    }
    out.tendons.push_back(std::move(t));
  }
  return out;
}

std::string format_point(const Eigen::Vector3d& p) {
  std::ostringstream out;
  out << std::setprecision(17) << p.x() << ' ' << p.y() << ' ' << p.z();
  return out.str();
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

FingerMesh read_msh_impl(const fs::path& path) {
  LineReader r(path);
  std::vector<std::string> tokens;
  int version = 0;  // 2 or 4
  NodeTable nodes;
  std::vector<std::array<int, 4>> tets;
  MarkerGroups markers;
  std::map<std::pair<int, long long>, std::vector<long long>> entity_groups;  // 4.1 entities
  bool have_nodes = false, have_elements = false;
  auto group_names = [&](int dim, const std::vector<long long>& physicals) {
    std::vector<std::string> names;
    for (long long p : physicals) {
      auto it = markers.names.find({dim, p});
      if (it != markers.names.end()) names.push_back(it->second);
    }
    return names;
  };
  while (r.next(tokens)) {
    const std::string section = tokens[0];
    if (section == "$MeshFormat") {
      const auto f = r.expect("the mesh format", 3);
      if (f[0] == "2.2" || f[0] == "2.1" || f[0] == "2") {
        version = 2;
      } else if (f[0] == "4.1") {
        version = 4;
      } else {
        r.fail("mesh format version " + f[0] + " is not supported; allowed 2.2 or 4.1 (ASCII)");
      }
      if (f[1] != "0") r.fail("binary .msh files are not supported; save as ASCII");
      expect_end(r, "$EndMeshFormat");
    } else if (version == 0) {
      r.fail("the file must start with $MeshFormat");
    } else if (section == "$PhysicalNames") {
      const long long n = r.count(r.expect("the physical name count")[0], "physical name count");
      for (long long i = 0; i < n; ++i) {
        const auto p = r.expect("a physical name", 3);
        std::string name = p[2];
        for (std::size_t k = 3; k < p.size(); ++k) name += " " + p[k];
        if (name.size() >= 2 && name.front() == '"' && name.back() == '"') {
          name = name.substr(1, name.size() - 2);
        }
        markers.names[{static_cast<int>(r.integer(p[0], "physical dimension")),
                       r.integer(p[1], "physical tag")}] = name;
      }
      expect_end(r, "$EndPhysicalNames");
    } else if (section == "$Entities" && version == 4) {
      const auto c = r.expect("the entity counts", 4);
      for (int dim = 0; dim < 4; ++dim) {
        const long long n = r.count(c[static_cast<std::size_t>(dim)], "entity count");
        for (long long i = 0; i < n; ++i) {
          const auto e = r.expect("an entity", dim == 0 ? 5 : 8);
          const std::size_t at = dim == 0 ? 4 : 7;
          const long long count = r.count(e[at], "physical tag count");
          if (e.size() < at + 1 + static_cast<std::size_t>(count))
            r.fail("entity has too few physical tags");
          auto& groups = entity_groups[{dim, r.integer(e[0], "entity tag")}];
          for (long long k = 0; k < count; ++k) {
            groups.push_back(
                std::abs(r.integer(e[at + 1 + static_cast<std::size_t>(k)], "physical tag")));
          }
        }
      }
      expect_end(r, "$EndEntities");
    } else if (section == "$Nodes") {
      have_nodes = true;
      if (version == 2) {
        const long long n = r.count(r.expect("the node count")[0], "node count");
        for (long long i = 0; i < n; ++i) {
          const auto p = r.expect("a node (tag x y z)", 4);
          if (p.size() != 4) r.fail("a node line must hold tag x y z");
          nodes.add(r, r.integer(p[0], "node tag"),
                    {r.number(p[1], "x"), r.number(p[2], "y"), r.number(p[3], "z")});
        }
      } else {
        const auto h = r.expect("the node header (blocks nodes min max)", 4);
        const int header_line = r.line();
        const long long blocks = r.count(h[0], "node block count");
        const long long total = r.count(h[1], "node count");
        for (long long b = 0; b < blocks; ++b) {
          const auto bh = r.expect("a node block header", 4);
          const bool parametric = bh[2] != "0";
          const long long n = r.count(bh[3], "nodes in block");
          std::vector<long long> tags;
          for (long long i = 0; i < n; ++i)
            tags.push_back(r.integer(r.expect("a node tag")[0], "node tag"));
          for (long long i = 0; i < n; ++i) {
            const auto p = r.expect("node coordinates", 3);
            if (!parametric && p.size() != 3)
              r.fail("node coordinates must be x y z (is a count wrong?)");
            nodes.add(r, tags[static_cast<std::size_t>(i)],
                      {r.number(p[0], "x"), r.number(p[1], "y"), r.number(p[2], "z")});
          }
        }
        if (static_cast<long long>(nodes.points.size()) != total) {
          r.fail_at(header_line, "$Nodes declares " + std::to_string(total) +
                                     " nodes but its blocks hold " +
                                     std::to_string(nodes.points.size()));
        }
      }
      expect_end(r, "$EndNodes");
    } else if (section == "$Elements") {
      if (!have_nodes) r.fail("$Elements before $Nodes");
      have_elements = true;
      if (version == 2) {
        const long long n = r.count(r.expect("the element count")[0], "element count");
        for (long long i = 0; i < n; ++i) {
          const auto e = r.expect("an element (tag type ntags tags... nodes...)", 3);
          const long long type = r.integer(e[1], "element type");
          const long long ntags = r.count(e[2], "tag count");
          if (e.size() < 3 + static_cast<std::size_t>(ntags))
            r.fail("element has fewer tags than it declares");
          std::vector<long long> physical;
          if (ntags > 0) physical.push_back(r.integer(e[3], "physical tag"));
          const int dim = type == 15 ? 0 : type == 1 ? 1 : type == 2 ? 2 : 3;
          add_element(r, nodes, type, e, 3 + static_cast<std::size_t>(ntags),
                      group_names(dim, physical), tets, markers);
        }
      } else {
        const auto h = r.expect("the element header (blocks elements min max)", 4);
        const int header_line = r.line();
        const long long blocks = r.count(h[0], "element block count");
        const long long total = r.count(h[1], "element count");
        long long seen = 0;
        for (long long b = 0; b < blocks; ++b) {
          const auto bh = r.expect("an element block header (dim entity type count)", 4);
          const int dim = static_cast<int>(r.integer(bh[0], "entity dimension"));
          const long long entity = r.integer(bh[1], "entity tag");
          const long long type = r.integer(bh[2], "element type");
          const long long n = r.count(bh[3], "elements in block");
          const auto it = entity_groups.find({dim, entity});
          const auto names =
              it == entity_groups.end() ? std::vector<std::string>{} : group_names(dim, it->second);
          for (long long i = 0; i < n; ++i) {
            add_element(r, nodes, type, r.expect("an element"), 1, names, tets, markers);
          }
          seen += n;
        }
        if (seen != total) {
          r.fail_at(header_line, "$Elements declares " + std::to_string(total) +
                                     " elements but its blocks hold " + std::to_string(seen));
        }
      }
      expect_end(r, "$EndElements");
    } else if (section[0] == '$') {
      skip_section(r, section);
    } else {
      r.fail("expected a section ($Nodes, $Elements, ...), got '" + section + "'");
    }
  }
  if (version == 0) throw InputError(path, "", "not a Gmsh file: no $MeshFormat section");
  if (!have_nodes || !have_elements)
    throw InputError(path, "", "the file needs $Nodes and $Elements");
  return assemble(path, nodes, tets, markers);
}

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

std::vector<int> to_vector(const Eigen::MatrixXi& m) {
  return {m.data(), m.data() + m.size()};
}
}  // namespace

void check_and_orient(TetMesh& mesh, const fs::path& file) {
  const Eigen::Index n = mesh.nodes.rows();
  if (mesh.tets.size() > 0 && (mesh.tets.minCoeff() < 0 || mesh.tets.maxCoeff() >= n)) {
    throw InputError(file, "tets", "node index out of range [0, " + std::to_string(n) + ")");
  }
  if (n == 0) throw InputError(file, "nodes", "the mesh has no nodes");
  const double scale = (mesh.nodes.colwise().maxCoeff() - mesh.nodes.colwise().minCoeff()).norm();
  const double tiny = 1e-12 * scale * scale * scale;
  for (Eigen::Index t = 0; t < mesh.tets.rows(); ++t) {
    double v6 = tet_signed_volume6(mesh, static_cast<int>(t));
    if (v6 < 0.0) {
      std::swap(mesh.tets(t, 2), mesh.tets(t, 3));
      v6 = -v6;
    }
    if (!(v6 > tiny)) {
      throw InputError(
          file, "tet " + std::to_string(t),
          "degenerate tetrahedron (zero volume) with nodes " + std::to_string(mesh.tets(t, 0)) +
              ", " + std::to_string(mesh.tets(t, 1)) + ", " + std::to_string(mesh.tets(t, 2)) +
              ", " + std::to_string(mesh.tets(t, 3)));
    }
  }
}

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
  return read_msh_impl(path);
}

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

FingerMesh read_mesh_file(const fs::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".msh") return read_msh(path);
  if (ext == ".mesh") return read_medit(path);
  throw InputError(path, "", "unknown mesh file extension '" + ext + "'; allowed .msh, .mesh");
}

void write_finger_mesh(Hdf5File& file, const FingerMesh& m) {
  file.write("mesh/nodes", m.mesh.nodes);
  file.write("mesh/tets", m.mesh.tets);
  file.write("mesh/pins", m.pins);
  file.write("mesh/fingertips", m.fingertips);
  for (std::size_t k = 0; k < m.tendons.size(); ++k) {
    const std::string name = "tendons/" + std::to_string(k) + "/nodes";
    file.write(name, m.tendons[k].nodes);
    file.write_attribute(name, "side", std::string(side_name(m.tendons[k].side)));
    file.write_attribute(name, "lateral", static_cast<long long>(m.tendons[k].lateral));
  }
}

FingerMesh read_finger_mesh(const Hdf5File& file) {
  FingerMesh m;
  m.mesh.nodes = file.read_matrix("mesh/nodes");
  m.mesh.tets = file.read_int_matrix("mesh/tets");
  if (file.exists("mesh/pins")) m.pins = to_vector(file.read_int_matrix("mesh/pins"));
  if (file.exists("mesh/fingertips"))
    m.fingertips = to_vector(file.read_int_matrix("mesh/fingertips"));
  for (int k = 0; file.exists("tendons/" + std::to_string(k) + "/nodes"); ++k) {
    const std::string name = "tendons/" + std::to_string(k) + "/nodes";
    MeshedTendon t;
    t.nodes = to_vector(file.read_int_matrix(name));
    t.side = file.read_string_attribute(name, "side") == "extensor" ? TendonSide::extensor
                                                                    : TendonSide::flexor;
    t.lateral = static_cast<int>(file.read_int_attribute(name, "lateral"));
    m.tendons.push_back(std::move(t));
  }
  return m;
}

void write_finger_mesh_h5(const fs::path& path, const FingerMesh& mesh) {
  write_atomically(path, [&](const fs::path& temporary) {
    Hdf5File file(temporary, Hdf5File::Mode::create);
    write_finger_mesh(file, mesh);
  });
}

VtuGrid finger_mesh_grid(const FingerMesh& m) {
  VtuGrid grid;
  const Eigen::Index nn = m.mesh.nodes.rows();
  grid.points = m.mesh.nodes;
  grid.cells = m.mesh.tets;
  Eigen::MatrixXd pin = Eigen::MatrixXd::Zero(nn, 1), tip = pin, tendon = pin;
  Eigen::MatrixXd order = Eigen::MatrixXd::Constant(nn, 1, -1.0);
  for (int n : m.pins) pin(n, 0) = 1.0;
  for (int n : m.fingertips) tip(n, 0) = 1.0;
  for (std::size_t k = 0; k < m.tendons.size(); ++k) {
    const auto& nodes = m.tendons[k].nodes;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      tendon(nodes[i], 0) = static_cast<double>(k + 1);
      order(nodes[i], 0) = static_cast<double>(i);
    }
  }
  grid.point_data["pin"] = pin;
  grid.point_data["fingertip"] = tip;
  grid.point_data["tendon"] = tendon;
  grid.point_data["tendon_order"] = order;
  return grid;
}

}  // namespace softdrone
