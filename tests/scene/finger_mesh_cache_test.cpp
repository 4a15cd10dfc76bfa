// The finger mesh cache: a design meshed once is given back unchanged (the same nodes, tets,
// pins and tendons as a fresh mesh_finger), and other options or another design mesh anew.
#include <gtest/gtest.h>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/scene/finger_mesh_cache.hpp"
#include "softdrone/scene/scene_file.hpp"

namespace softdrone {
namespace {

TEST(FingerMeshCache, GivesBackTheMeshOfADesignSeenBefore) {
  const FingerDesign design = load_finger_design(SOFTDRONE_SOURCE_DIR "/geometry/design1.json");
  MeshingOptions coarse;
  coarse.edge_length = 0.025;
  coarse.facet_distance = 0.002;
  FingerMeshCache cache;
  const FingerMesh first = cache.mesh(design, coarse);
  const FingerMesh again = cache.mesh(design, coarse);
  EXPECT_EQ(cache.hits(), 1u);
  EXPECT_EQ(cache.misses(), 1u);
  const FingerMesh fresh = mesh_finger(design, coarse);
  EXPECT_EQ(again.mesh.nodes, fresh.mesh.nodes);
  EXPECT_EQ(again.mesh.tets, fresh.mesh.tets);
  EXPECT_EQ(again.mesh.nodes, first.mesh.nodes);
  EXPECT_EQ(again.pins, fresh.pins);
  ASSERT_EQ(again.tendons.size(), fresh.tendons.size());
  for (std::size_t t = 0; t < fresh.tendons.size(); ++t)
    EXPECT_EQ(again.tendons[t].nodes, fresh.tendons[t].nodes) << t;
  // Another edge length, or another design, is meshed anew.
  MeshingOptions finer = coarse;
  finer.edge_length = 0.022;
  (void)cache.mesh(design, finer);
  FingerDesign longer = design;
  longer.length += 0.01;
  (void)cache.mesh(longer, coarse);
  EXPECT_EQ(cache.misses(), 3u);
  EXPECT_EQ(cache.hits(), 1u);
}

}  // namespace
}  // namespace softdrone
