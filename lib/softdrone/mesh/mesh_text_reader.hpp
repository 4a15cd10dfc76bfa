#pragma once
// What the text mesh readers (Gmsh .msh, MEDIT .mesh) share: a line tokenizer that names the
// file and line in its errors, the node table, the marker groups and their assembly into a
// FingerMesh. Internal to lib/softdrone/mesh (mesh_io.hpp is the interface).
#include <Eigen/Core>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "softdrone/io/input_error.hpp"
#include "softdrone/mesh/finger_mesh.hpp"

namespace softdrone::mesh_text {
namespace fs = std::filesystem;

const char* side_name(TendonSide side);
// The Gmsh physical group name of tendon K: tendon_<k>_<flexor|extensor>_<lateral>.
std::string tendon_group_name(int k, const MeshedTendon& t);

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

// The mesh of NODES and TETS with the markers' pins, fingertips and tendons (tendon groups
// tendon_<k>_<side>_<lateral>, chained from the tip, numbered without gaps); oriented and
// checked (check_and_orient).
FingerMesh assemble(const fs::path& file, const NodeTable& nodes,
                    const std::vector<std::array<int, 4>>& tets, const MarkerGroups& markers);

// x y z with 17 significant digits (exact round trips).
std::string format_point(const Eigen::Vector3d& p);

}  // namespace softdrone::mesh_text
