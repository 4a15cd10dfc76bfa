#include "softdrone/fem/contact_options.hpp"

#include <cmath>

namespace softdrone {

bool ContactOptions::is_valid(std::string* error) const {
  auto fail = [&](const char* message) {
    if (error) *error = message;
    return false;
  };
  if (!(stiffness_scale > 0.0 && std::isfinite(stiffness_scale)))
    return fail("stiffness_scale must be in (0, inf)");
  if (!(margin_scale > 0.0 && margin_scale < 1.0)) return fail("margin_scale must be in (0, 1)");
  return true;
}

}  // namespace softdrone
