#pragma once
// What the Python IkResult holds: an IK's result and, for ik(), the forward model's Newton
// iterations (0 for the IKs of a grasp plan) and, on a reduced model, its certificate report.
#include <nlohmann/json.hpp>
#include <optional>

#include "softdrone/ik/tendon_ik.hpp"

namespace softdrone::python {

struct IkAnswer {
  ik::IkResult result;
  int newton_iterations = 0;
  std::optional<nlohmann::json> rom;
  std::optional<nlohmann::json> polish;  // ik(..., polish=True): PolishedAnswer::to_json()
};

}  // namespace softdrone::python
