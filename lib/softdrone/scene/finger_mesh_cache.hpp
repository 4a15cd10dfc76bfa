#pragma once
// Meshes of finger designs kept by one owner for reuse (a study run's trials mesh the same
// design each time: 10-15 s of CGAL at 12 mm). mesh_finger is deterministic for a design and
// its options, so a design seen before gets a copy of its first mesh. Thread-safe; no global
// state: the owner passes the cache to the scene reader.
#include <cstddef>
#include <map>
#include <mutex>
#include <string>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/mesh/cgal_finger_mesher.hpp"

namespace softdrone {

class FingerMeshCache {
 public:
  // mesh_finger(DESIGN, OPTIONS), from the cache when this design and these options were meshed
  // before (the key: the design's canonical JSON and every option).
  FingerMesh mesh(const FingerDesign& design, const MeshingOptions& options);
  std::size_t hits() const;
  std::size_t misses() const;

 private:
  mutable std::mutex m_mutex;
  std::map<std::string, FingerMesh> m_meshes;
  std::size_t m_hits = 0, m_misses = 0;
};

}  // namespace softdrone
