#pragma once
// Compressible neo-Hookean material parameters (thesis Sec. 4.1.2, eq. (6.5)).
#include <string>

namespace softdrone {

// Isotropic material in SI units. Dragon Skin 30 (thesis Sec. 4.1.2) is the default.
// @pre youngs_modulus > 0 (Pa), -1 < poisson_ratio < 0.5, density >= 0 (kg/m^3).
struct Material {
  double youngs_modulus = 1.0e6;  // Pa
  double poisson_ratio = 0.25;    // dimensionless
  double density = 1000.0;        // kg/m^3

  // Lame parameters (Pa): mu = E / (2 (1 + nu)), lambda = nu E / ((1 + nu)(1 - 2 nu)).
  // The thesis calls lambda "kappa" in (6.5); its Sec. 4.1.2 quotes 333333 Pa for Dragon Skin,
  // which its own formula does not give (it gives 400000 Pa): we use the formula.
  double mu() const;
  double lambda() const;
  // False (and a reason in ERROR) when a precondition above is violated.
  bool is_valid(std::string* error = nullptr) const;
};

}  // namespace softdrone
