#pragma once
// The coarse Design 2 finger of the reduced-model-in-time tests (finger 0 at 16 mm linear tets,
// the calibrated lengths) and the narrow training box its reduced model is trained over.
#include <Eigen/Core>

#include "softdrone/rom/rom_training.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "support/design_scene.hpp"

namespace softdrone::test {

inline FemScene coarse_design2_finger(const TempDir& dir) {
  return load_fem_scene(write_design2_scene(
      dir, R"("fingers": [0], "edge_length_m": 0.016, "facet_distance_m": 0.002)", 1,
      "0.19, 0.19, 0.208, 0.208"));
}

// Ten samples of flexors 195-220 mm and extensors 180-200 mm, base accelerations up to 3 m/s^2,
// VALIDATION held out.
inline RomTrainingOptions narrow_training_box(int validation) {
  RomTrainingOptions o;
  o.samples = 10;
  o.validation = validation;
  o.rest_length_min = Eigen::Vector2d(0.195, 0.180);
  o.rest_length_max = Eigen::Vector2d(0.220, 0.200);
  o.max_acceleration = 3.0;
  return o;
}

}  // namespace softdrone::test
