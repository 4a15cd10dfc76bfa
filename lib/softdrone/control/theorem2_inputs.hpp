#pragma once
// The inputs of one Theorem 2 analysis as `softdrone stability` and the Python stability() take
// them: a config file's setup keys and load (all optional), values given beside it (flags,
// keyword arguments) on top; and its answer as the `stability --json` object.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "softdrone/control/theorem2_analysis.hpp"
#include "softdrone/rom/rom_choice.hpp"

namespace softdrone {

// Values given beside the config file; each replaces the config's key of the same name.
struct Theorem2Overrides {
  std::optional<double> k_v, k_r, k_omega, mass, inertia, m_L, theta_d, theta0, duration;
  std::optional<std::string> load;  // a load spec (make_load_torque); paths from the working dir
  ModelChoice model;                // --rom / --full of an FEM load
};

struct Theorem2Inputs {
  Theorem2Setup setup;  // not validated yet
  std::string load = "rigid";
  std::filesystem::path load_base_dir;  // of relative paths in LOAD
  ModelChoice model;                    // of an FEM load: --rom / --full (else its scene's)
};

// CONFIG (empty: none) read with read_theorem2_setup plus its "load" key (errors name the file),
// then OVERRIDES. Defaults: Theorem2Setup's, with m_L = 0.02 kg m.
Theorem2Inputs read_theorem2_inputs(const std::filesystem::path& config,
                                    const Theorem2Overrides& overrides);

struct Theorem2Answer {
  Theorem2Setup setup;         // as analysed: m_L is the load model's own first moment
  std::string load;            // the load model's description
  nlohmann::json load_report;  // LoadTorque::report(): "load_report" in the JSON if not null
  Theorem2Report report;
  // The report's object with "load" and "params" (the `stability --json` object).
  nlohmann::json to_json() const;
};

// Validates INPUTS (InputError naming the field), builds its load model (LOAD_OPTION names the
// load in messages) and analyses it.
// CANCEL (optional) is polled by an FEM load's solves (ComputationError once true).
Theorem2Answer analyze_theorem2(const Theorem2Inputs& inputs,
                                const std::string& load_option = "load",
                                const std::function<bool()>& cancel = {});

}  // namespace softdrone
