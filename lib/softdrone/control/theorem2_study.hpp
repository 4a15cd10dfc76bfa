#pragma once
// The Theorem 2 sweep (studies/theorem2_gains.json): gain sets x k_r scales x loads x theta_d x
// theta0. Writes, under OUT_DIR: summary.csv and summary.md (one row per run), summary.json
// (rows plus every violation with the run that produced it) and plots/*.png (V_theta(t),
// theta(t), error norms) for each gain set and scale at the first theta_d and theta0.
//
// Study file keys: "cases": [{"name": str, ...setup keys of read_theorem2_setup...}],
// "loads": [load specs], optional "k_r_scale": [..] (default [1]), "theta_d": [..],
// "theta0": [..] (default: the case's value), "duration" (s), "plots" (default true).
#include <filesystem>
#include <nlohmann/json.hpp>

#include "softdrone/rom/rom_choice.hpp"

namespace softdrone {

// Returns {"status", "runs", "violation_total", "rows": [...], "summary_markdown", ...}.
// Throws InputError for a bad study file (nothing is written then). MODEL: the command's --rom
// / --full for the fem:SCENE loads (else each scene's "rom").
nlohmann::json run_theorem2_study(const std::filesystem::path& study,
                                  const std::filesystem::path& out_dir,
                                  const ModelChoice& model = {});

}  // namespace softdrone
