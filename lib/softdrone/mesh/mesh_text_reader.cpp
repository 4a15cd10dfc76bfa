#include "softdrone/mesh/mesh_text_reader.hpp"

#include <algorithm>
#include <iomanip>

#include "softdrone/mesh/mesh_io.hpp"

namespace softdrone::mesh_text {
namespace {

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

}  // namespace

const char* side_name(TendonSide side) {
  return side == TendonSide::flexor ? "flexor" : "extensor";
}

std::string tendon_group_name(int k, const MeshedTendon& t) {
  return "tendon_" + std::to_string(k) + "_" + side_name(t.side) + "_" + std::to_string(t.lateral);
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

}  // namespace softdrone::mesh_text
