#pragma once
// Summaries of a study table: CSV export, the Pareto front of workspace (maximised) against
// adaptability (the longest rigid segment, minimised), a heat map over two varied parameters,
// and where reference designs (the thesis' Design 2 and Design 1) sit on them.
//
// Files written to the output folder (each atomically):
//   rows.csv        every row (index, status, reason, time_s, parameters, metrics)
//   pareto.csv      the non-dominated feasible rows, by increasing minimised metric
//   pareto.png      all feasible designs, the front and the reference designs
//   heat_map.png    the heat-map value over the two heat-map parameters (best over the others)
//   summary.json    counts, front, references (metrics, parameters, rows dominating them)
//   summary.md      the same as Markdown tables
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "softdrone/study/study_table.hpp"

namespace softdrone {

struct StudySummaryOptions {
  // Empty: the study file's "summary" options (or workspace_m2 / longest_rigid_segment_m).
  std::string maximize, minimize;
  std::string heat_x, heat_y, heat_value;
  bool plots = true;  // false: CSV and JSON only (no gnuplot)
};

// Indices into ROWS of the non-dominated rows (status ok, both columns finite): no other
// such row has MAXIMIZE >= and MINIMIZE <= with one of them strict. Sorted by MINIMIZE.
std::vector<std::size_t> pareto_front(const std::vector<StudyRow>& rows,
                                      std::size_t maximize_column, std::size_t minimize_column);

// Writes the summary files of TABLE_FILE into OUT_DIR; returns summary.json's content.
nlohmann::json write_study_summary(const std::filesystem::path& table_file,
                                   const std::filesystem::path& out_dir,
                                   const StudySummaryOptions& options = {});

}  // namespace softdrone
