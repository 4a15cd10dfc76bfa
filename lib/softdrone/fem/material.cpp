#include "softdrone/fem/material.hpp"

#include <cmath>

namespace softdrone {

double Material::mu() const {
  return youngs_modulus / (2.0 * (1.0 + poisson_ratio));
}

double Material::lambda() const {
  return poisson_ratio * youngs_modulus / ((1.0 + poisson_ratio) * (1.0 - 2.0 * poisson_ratio));
}

bool Material::is_valid(std::string* error) const {
  auto fail = [&](const char* message) {
    if (error) *error = message;
    return false;
  };
  if (!(youngs_modulus > 0.0) || !std::isfinite(youngs_modulus))
    return fail("youngs_modulus must be in (0, inf) Pa");
  if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5))
    return fail("poisson_ratio must be in (-1, 0.5)");
  if (!(density >= 0.0) || !std::isfinite(density))
    return fail("density must be in [0, inf) kg/m^3");
  return true;
}

}  // namespace softdrone
