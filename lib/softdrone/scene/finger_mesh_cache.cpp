#include "softdrone/scene/finger_mesh_cache.hpp"

#include <cstdio>

#include "softdrone/geometry/design_writer.hpp"

namespace softdrone {
namespace {

std::string cache_key(const FingerDesign& design, const MeshingOptions& o) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, "|%.17g|%.17g|%.17g|%.17g|%d|%.17g|%d|%d|%u", o.edge_length,
                o.facet_distance, o.facet_angle_deg, o.cell_radius_edge_ratio, int(o.optimize),
                o.sliver_bound_deg, int(o.lloyd), int(o.odt), o.seed);
  return design_to_json(design).dump() + buffer;
}

}  // namespace

FingerMesh FingerMeshCache::mesh(const FingerDesign& design, const MeshingOptions& options) {
  const std::string key = cache_key(design, options);
  {
    std::lock_guard<std::mutex> lock(m_mutex);
    if (const auto it = m_meshes.find(key); it != m_meshes.end()) {
      ++m_hits;
      return it->second;
    }
  }
  // Meshed outside the lock: two threads asking for one new design both mesh it (the same
  // mesh, deterministic), and the first stored is kept.
  FingerMesh meshed = mesh_finger(design, options);
  std::lock_guard<std::mutex> lock(m_mutex);
  ++m_misses;
  return m_meshes.emplace(key, std::move(meshed)).first->second;
}

std::size_t FingerMeshCache::hits() const {
  std::lock_guard<std::mutex> lock(m_mutex);
  return m_hits;
}

std::size_t FingerMeshCache::misses() const {
  std::lock_guard<std::mutex> lock(m_mutex);
  return m_misses;
}

}  // namespace softdrone
