#pragma once
// Writes a FingerDesign as a design file (the format load_finger_design reads), for the
// optimizer's results under geometry/optimized/.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "softdrone/geometry/finger_design.hpp"

namespace softdrone {

// The design file content of DESIGN: the registry's parameters at their file keys
// (design_parameter_registry.hpp), then the joint positions (only where they differ from the
// segment-ratio boundaries, which load_finger_design uses by default), tendons and placement.
nlohmann::json design_to_json(const FingerDesign& design, const std::string& description = "");

// Writes the design file atomically.
void write_finger_design(const std::filesystem::path& path, const FingerDesign& design,
                         const std::string& description = "");

}  // namespace softdrone
