#pragma once
// Two facing Design 2 fingers (0 and 2, finger 2 finger 0 turned half a turn), linear tets at
// 16 mm, without contact between them (the reduced model has none): the scene of the reduced-
// model tests, whose trainings take seconds. Written as DIR/design2_scene.json.
#include <string>

#include "softdrone/scene/scene_file.hpp"
#include "support/design_scene.hpp"

namespace softdrone::test {

inline FemScene coarse_facing_fingers(const TempDir& dir, const std::string& rest_lengths) {
  FemScene scene = load_fem_scene(write_design2_scene(
      dir, R"("fingers": [0, 2], "edge_length_m": 0.016, "facet_distance_m": 0.002)", 1,
      rest_lengths));
  scene.finger_contact.enabled = false;
  return scene;
}

}  // namespace softdrone::test
