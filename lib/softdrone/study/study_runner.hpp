#pragma once
// Runs a study: evaluates the samples of one shard in parallel (OpenMP), appends each result
// row to the HDF5 table as soon as it is computed (flushed), and on start skips the rows the
// table already holds, so that a killed run resumed with the same command ends with exactly
// the rows of an uninterrupted run. When the shard is complete the table is rewritten sorted
// by sample index (atomically), so the final file does not depend on thread timing.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "softdrone/study/study_spec.hpp"
#include "softdrone/study/study_table.hpp"

namespace softdrone {

struct StudyShard {
  int index = 0;  // K in 0..count-1 (Slurm: SLURM_ARRAY_TASK_ID with --array=0-(N-1))
  int count = 1;  // N
  bool owns(long long sample) const { return sample % count == index; }
  std::string to_string() const;
  // Parses "K/N"; throws InputError naming OPTION.
  static StudyShard parse(const std::string& option, const std::string& text);
};

struct StudyRunOptions {
  StudyShard shard;
  int threads = 0;       // 0: OpenMP's default
  bool progress = true;  // progress bar on stderr
  // Test hook simulating a kill: after this many rows appended in this run, the process ends
  // at once with std::_Exit (no destructors, no close). Negative: never.
  long long abort_after_rows = -1;
  // Called after each row evaluated in this run with the rows evaluated so far and the number
  // pending at the start, one call at a time, from the evaluating threads; returning false
  // starts no further sample (the rows done are in the table, which resumes). Empty: none.
  std::function<bool(long long done, long long pending)> on_row;
};

struct StudyRunSummary {
  long long shard_samples = 0;                                // samples owned by the shard
  long long existing = 0;                                     // rows found in the table and skipped
  long long evaluated = 0;                                    // rows computed in this run
  long long ok = 0, infeasible = 0, timeout = 0, failed = 0;  // over all rows of the table
  double time_s = 0.0;
  bool complete = false;
};

StudyTableHeader study_table_header(const StudySpec& spec, const StudyShard& shard);

StudyRunSummary run_study(const StudySpec& spec, const std::filesystem::path& out,
                          const StudyRunOptions& options);

// Merges shard tables of one study (same fingerprint and columns). A sample present in
// several inputs must have identical rows (apart from time_s). The result is sorted by index,
// marked shard "0/1", and complete if every sample is present. Throws InputError otherwise.
StudyTable merge_study_tables(const std::vector<std::filesystem::path>& inputs);

// True if the two rows hold the same result (index, status, reason and values; NaN equals
// NaN; time_s is ignored).
bool same_result(const StudyRow& a, const StudyRow& b);

}  // namespace softdrone
