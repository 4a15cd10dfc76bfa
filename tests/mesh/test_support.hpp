#pragma once
// Shared helpers for the mesh tests: the CGAL meshes are made once per process (coarse, to keep
// the suite fast); the CLI runs through support/cli.hpp.
#include <filesystem>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/mesh/cgal_finger_mesher.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace softdrone::test {

inline const std::filesystem::path kGeometry =
    std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry";
inline const std::filesystem::path kMeshData =
    std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "tests" / "data" / "mesh";
// Coarse enough for a fast suite, fine enough for two elements through the thinnest bridge.
inline constexpr double kTestEdgeLength = 0.006;

inline const FingerDesign& design2() {
  static const FingerDesign d = load_finger_design(kGeometry / "design2.json");
  return d;
}

inline const FingerMesh& design2_mesh() {
  static const FingerMesh m = [] {
    MeshingOptions o;
    o.edge_length = kTestEdgeLength;
    return mesh_finger(design2(), o);
  }();
  return m;
}

}  // namespace softdrone::test
