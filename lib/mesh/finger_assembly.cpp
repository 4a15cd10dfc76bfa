#include "mesh/finger_assembly.hpp"

namespace softdrone {

TetMesh place_copies(const TetMesh& mesh, const std::vector<Eigen::Isometry3d>& transforms) {
  const auto nn = mesh.nodes.rows();
  const auto nt = mesh.tets.rows();
  const auto copies = static_cast<Eigen::Index>(transforms.size());
  TetMesh out;
  out.nodes.resize(nn * copies, 3);
  out.tets.resize(nt * copies, 4);
  for (Eigen::Index c = 0; c < copies; ++c) {
    const Eigen::Isometry3d& placement = transforms[static_cast<std::size_t>(c)];
    for (Eigen::Index n = 0; n < nn; ++n) {
      out.nodes.row(c * nn + n) =
          (placement * Eigen::Vector3d(mesh.nodes.row(n).transpose())).transpose();
    }
    out.tets.middleRows(c * nt, nt) = mesh.tets.array() + static_cast<int>(c * nn);
  }
  return out;
}

FingerMesh mesh_gripper(const FingerMesh& finger, const FingerDesign& design) {
  const auto placements = design.finger_placements();
  FingerMesh out;
  out.mesh = place_copies(finger.mesh, placements);
  const int nn = static_cast<int>(finger.mesh.nodes.rows());
  for (int c = 0; c < static_cast<int>(placements.size()); ++c) {
    for (int n : finger.pins) out.pins.push_back(c * nn + n);
    for (int n : finger.fingertips) out.fingertips.push_back(c * nn + n);
    for (const MeshedTendon& t : finger.tendons) {
      MeshedTendon moved = t;
      for (int& n : moved.nodes) n += c * nn;
      out.tendons.push_back(std::move(moved));
    }
  }
  return out;
}

}  // namespace softdrone
