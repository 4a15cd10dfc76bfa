#pragma once
// Unit conversions. SI everywhere (docs/architecture.md, "Units"); degrees only at the edges,
// where a JSON key ends in _deg or a report prints an angle.
#include <numbers>

namespace softdrone {

inline constexpr double kDeg = std::numbers::pi / 180.0;  // rad per degree

}  // namespace softdrone
