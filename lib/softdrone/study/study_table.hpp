#pragma once
// The result table of a study: one HDF5 compound dataset "study/rows" with one row per
// evaluated design, appended and flushed row by row so that a killed run loses at most the
// rows being computed, and a resumed run skips the rows already present.
//
// Row members: index (int64, the sample index), status (int32, RowStatus), reason (string),
// time_s (float64), then one float64 per column (the varied parameters, then the metrics).
// Attributes on "study": name, model, fingerprint, columns (JSON list), parameter_count,
// sample_count, shard ("K/N"), complete (0/1), spec (the study file's JSON), spec_file.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace softdrone {

enum class RowStatus : int { ok = 0, infeasible = 1, timeout = 2, failed = 3 };
const char* to_string(RowStatus status);

struct StudyRow {
  long long index = 0;
  RowStatus status = RowStatus::ok;
  // why a design is infeasible (empty when ok; a grasp row's: the trial outcome's reason);
  // truncated to kReasonBytes-1
  std::string reason;
  double time_s = 0.0;
  std::vector<double> values;  // parameters then metrics (NaN where not computed)
};

struct StudyTableHeader {
  std::string name;
  std::string model;
  std::string fingerprint;
  std::vector<std::string> columns;
  int parameter_count = 0;
  long long sample_count = 0;
  std::string shard = "0/1";
  bool complete = false;
  std::string spec_json;
  std::string spec_file;
};

inline constexpr std::size_t kReasonBytes = 256;

struct StudyTable {
  StudyTableHeader header;
  std::vector<StudyRow> rows;
};

// Reads a table; throws ComputationError if the file is not a readable study table.
StudyTable read_study_table(const std::filesystem::path& path);

// Writes TABLE (rows sorted by index) atomically (temporary file + rename).
void write_study_table(const std::filesystem::path& path, const StudyTable& table);

// Appends rows to a table file, creating it if needed. Each append is flushed to disk.
class StudyTableWriter {
 public:
  // Opens PATH for appending rows under HEADER; if PATH exists it must hold a table with the
  // same fingerprint and columns (InputError otherwise) and its rows are returned by rows().
  StudyTableWriter(const std::filesystem::path& path, const StudyTableHeader& header);
  ~StudyTableWriter();
  StudyTableWriter(const StudyTableWriter&) = delete;
  StudyTableWriter& operator=(const StudyTableWriter&) = delete;

  const std::vector<StudyRow>& existing_rows() const { return m_existing; }
  void append(const StudyRow& row);  // writes and flushes one row
  // Writes ROWS at once (one extent change, one write) and flushes; the runner passes the rows
  // that completed while the previous append was flushing.
  void append(const std::vector<StudyRow>& rows);
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
  std::vector<StudyRow> m_existing;
};

// Writes TABLE as CSV (header line, one line per row, parameters and metrics by column name).
void write_study_csv(const std::filesystem::path& path, const StudyTable& table);

}  // namespace softdrone
