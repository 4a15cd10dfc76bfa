#include "softdrone/mesh/finger_assembly.hpp"

#include "softdrone/geometry/finger_surface.hpp"

namespace softdrone {

TetMesh place_copies(const TetMesh& mesh, const std::vector<Eigen::Isometry3d>& transforms) {
  TetMesh out;
  place_copies(mesh.nodes, mesh.tets, transforms, out.nodes, out.tets);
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
