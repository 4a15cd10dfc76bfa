#pragma once
// The grasp study's summaries (thesis Figs. 4-3 to 4-5), from the "outcome_code" column:
//   outcome_map[_<panel>].png  each (x, y) cell marked by its most frequent outcome (success,
//                              miss, knocked away, post-grasp failure), one map per level of
//                              the panel parameter (the soft and the stiffer gripper)
//   outcome_map.csv            x, y, panel, trials, and the count of each outcome per cell
//   rates.png, rates.csv       the success and post-grasp failure rates per level of the bar
//                              axis (the grasp speed), one bar group per level of the group
//                              parameter (the soft and the rigid gripper's trial)
// Rows that are not ok (failed, timeout) count as trials without an outcome ("no_outcome").
#include <filesystem>
#include <nlohmann/json.hpp>

#include "softdrone/study/study_spec.hpp"
#include "softdrone/study/study_table.hpp"

namespace softdrone {

// Writes the summaries SPEC asks for into OUT_DIR (PNGs only with PLOTS); returns their entries
// for summary.json ("outcome_map", "rates").
nlohmann::json write_grasp_summaries(const StudyTable& table, const StudySpec& spec,
                                     const std::filesystem::path& out_dir, bool plots);

}  // namespace softdrone
