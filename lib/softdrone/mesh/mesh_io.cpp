#include "softdrone/mesh/mesh_io.hpp"

#include <string>
#include <vector>

#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/mesh/mesh_text_reader.hpp"

namespace softdrone {
namespace {
namespace fs = std::filesystem;
using mesh_text::side_name;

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
