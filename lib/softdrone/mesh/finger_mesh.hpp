#pragma once
// A meshed finger with what the FEM needs marked on it (all indices zero-based into
// mesh.nodes). Produced by mesh_finger (lib/softdrone/mesh/cgal_finger_mesher.hpp) or read from
// files.
#include <vector>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/mesh_data/tet_mesh.hpp"

namespace softdrone {

// One tendon's via-point nodes, ordered from the fingertip attachment to the base exit.
struct MeshedTendon {
  TendonSide side = TendonSide::flexor;
  int lateral = 0;  // as in TendonPath: 0 for y < 0, 1 for y > 0
  std::vector<int> nodes;
};

struct FingerMesh {
  TetMesh mesh;                       // in the finger frame of FingerDesign
  std::vector<int> pins;              // nodes on the mounting face x = 0
  std::vector<int> fingertips;        // the fingertip node(s)
  std::vector<MeshedTendon> tendons;  // flexors then extensors, as FingerDesign::tendon_paths
};

}  // namespace softdrone
