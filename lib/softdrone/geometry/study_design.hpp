#pragma once
// A design as studies and the optimizer vary it: the finger design and the material of an FEM
// evaluation. The design parameter registry (design_parameter_registry.hpp) reads and writes
// both.
#include "softdrone/geometry/finger_design.hpp"

namespace softdrone {

// The material of an FEM evaluation (Pa, -, kg/m^3); ignored by the kinematic model.
struct StudyMaterial {
  double youngs_modulus = 5.0e5;  // Pa
  double poisson_ratio = 0.45;    // @pre -1 < poisson_ratio < 0.5
  double density = 1080.0;        // kg/m^3
};

// One design to evaluate: the finger design with overrides applied, and the material.
struct StudyDesign {
  FingerDesign finger;
  StudyMaterial material;
};

}  // namespace softdrone
