#include "softdrone/study/study_runner.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <optional>
#include <unordered_set>

#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/study/study_evaluator.hpp"

namespace softdrone {

std::string StudyShard::to_string() const {
  return std::to_string(index) + "/" + std::to_string(count);
}

StudyShard StudyShard::parse(const std::string& option, const std::string& text) {
  const auto slash = text.find('/');
  StudyShard shard;
  bool ok = slash != std::string::npos;
  if (ok) {
    try {
      std::size_t used_k = 0, used_n = 0;
      const std::string k = text.substr(0, slash), n = text.substr(slash + 1);
      shard.index = std::stoi(k, &used_k);
      shard.count = std::stoi(n, &used_n);
      ok = used_k == k.size() && used_n == n.size();
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!ok || shard.count < 1 || shard.index < 0 || shard.index >= shard.count) {
    throw InputError("", option, "expected K/N with N >= 1 and 0 <= K < N, got \"" + text + "\"");
  }
  return shard;
}

StudyTableHeader study_table_header(const StudySpec& spec, const StudyShard& shard) {
  StudyTableHeader h;
  h.name = spec.name;
  h.model = to_string(spec.model);
  h.fingerprint = spec.fingerprint;
  h.columns = spec.parameter_names();
  for (const auto& c : spec.metric_columns()) h.columns.push_back(c);
  h.parameter_count = static_cast<int>(spec.parameters.size());
  h.sample_count = spec.sample_count;
  h.shard = shard.to_string();
  h.spec_json = spec.source_json;
  h.spec_file = std::filesystem::absolute(spec.file).lexically_normal().string();
  return h;
}

bool same_result(const StudyRow& a, const StudyRow& b) {
  if (a.index != b.index || a.status != b.status || a.reason != b.reason ||
      a.values.size() != b.values.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    const double x = a.values[i], y = b.values[i];
    if (!(x == y || (std::isnan(x) && std::isnan(y)))) return false;
  }
  return true;
}

namespace {
void count_status(const StudyRow& row, StudyRunSummary& s) {
  switch (row.status) {
    case RowStatus::ok:
      ++s.ok;
      break;
    case RowStatus::infeasible:
      ++s.infeasible;
      break;
    case RowStatus::timeout:
      ++s.timeout;
      break;
    case RowStatus::failed:
      ++s.failed;
      break;
  }
}

// What a run starts from: the rows of the table it keeps, and the shard's samples without one.
struct ResumePoint {
  std::vector<StudyRow> rows;
  std::vector<long long> pending;
};

// Step 1 of run_study: the rows already in the table to keep, the samples still to evaluate.
ResumePoint resume_point(const StudySpec& spec, const std::filesystem::path& out,
                         const StudyRunOptions& options, const StudyTableWriter& writer,
                         StudyRunSummary& summary) {
  ResumePoint resume;
  std::unordered_set<long long> done;
  for (const auto& row : writer.existing_rows()) {
    // Rows of other shards or duplicates cannot come from this runner; ignore them loudly.
    if (row.index < 0 || row.index >= spec.sample_count || !options.shard.owns(row.index) ||
        !done.insert(row.index).second) {
      log_info("warning: ignoring unexpected row " + std::to_string(row.index) + " in " +
               out.string());
      continue;
    }
    resume.rows.push_back(row);
  }
  for (long long i = 0; i < spec.sample_count; ++i) {
    if (!options.shard.owns(i)) continue;
    ++summary.shard_samples;
    if (!done.count(i)) resume.pending.push_back(i);
  }
  summary.existing = summary.shard_samples - static_cast<long long>(resume.pending.size());
  if (summary.existing > 0) {
    log_info("resuming " + out.string() + ": " + std::to_string(summary.existing) + " of " +
             std::to_string(summary.shard_samples) + " rows present");
  }
  return resume;
}

// Step 2 of run_study: one sample evaluated into its row (parameters, then metrics).
StudyRow evaluate_row(const StudySpec& spec, long long index) {
  const auto t0 = std::chrono::steady_clock::now();
  const Evaluation e = evaluate_sample(spec, index, Deadline::after(spec.time_limit_s));
  StudyRow row;
  row.index = index;
  row.status = e.status;
  row.reason = e.reason.substr(0, kReasonBytes - 1);
  row.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  row.values = spec.samples[static_cast<std::size_t>(index)];
  row.values.insert(row.values.end(), e.metrics.begin(), e.metrics.end());
  return row;
}

// Step 3 of run_study: the buffer through which completed rows reach the table.
// Completed rows go to a buffer; whichever thread finds the writer free appends the whole
// buffer and flushes it. At low rates that is one row per flush; when rows complete faster
// than a flush takes, they are written in small batches instead of queueing on a lock.
class BufferedRowWriter {
 public:
  // Appends to WRITER and, once written, to ROWS; ABORT_AFTER_ROWS as in StudyRunOptions.
  BufferedRowWriter(StudyTableWriter& writer, std::vector<StudyRow>& rows,
                    long long abort_after_rows)
      : writer_(writer), rows_(rows), abort_after_rows_(abort_after_rows) {}

  // Adds a completed row to the buffer (thread-safe).
  void push(StudyRow row) {
    std::lock_guard<std::mutex> lock(buffer_mutex_);
    buffer_.push_back(std::move(row));
  }

  // Writes the buffer unless another thread is writing (that thread will pick our rows up).
  void drain() {
    while (true) {
      std::unique_lock<std::mutex> writing(write_mutex_, std::try_to_lock);
      if (!writing.owns_lock()) return;  // the writing thread will pick our rows up
      while (true) {
        std::vector<StudyRow> batch;
        if (!take_batch(batch)) break;
        if (write_error_.empty() && !batch.empty()) {
          try {
            writer_.append(batch);
            rows_.insert(rows_.end(), batch.begin(), batch.end());
            appended_ += static_cast<long long>(batch.size());
          } catch (const std::exception& ex) {
            write_error_ = ex.what();
          }
        }
        if (abort_after_rows_ >= 0 && appended_ >= abort_after_rows_) {
          std::_Exit(137);  // simulated kill: no close, no destructors
        }
      }
      writing.unlock();
      // A row pushed while we held the writer but after our last look must not be stranded.
      std::lock_guard<std::mutex> lock(buffer_mutex_);
      if (buffer_.empty()) return;
    }
  }

  long long appended() const { return appended_; }
  const std::string& write_error() const { return write_error_; }

 private:
  // Moves the rows to write next out of the buffer into BATCH; false when the buffer is empty.
  bool take_batch(std::vector<StudyRow>& batch) {
    std::lock_guard<std::mutex> lock(buffer_mutex_);
    if (buffer_.empty()) return false;
    if (abort_after_rows_ >= 0) {
      // The kill simulation stops at exactly abort_after_rows rows.
      const auto take = static_cast<std::size_t>(std::min<long long>(
          static_cast<long long>(buffer_.size()), std::max(0LL, abort_after_rows_ - appended_)));
      batch.assign(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(take));
      buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(take));
    } else {
      batch.swap(buffer_);
    }
    return true;
  }

  StudyTableWriter& writer_;
  std::vector<StudyRow>& rows_;
  const long long abort_after_rows_;
  std::mutex buffer_mutex_, write_mutex_;
  std::vector<StudyRow> buffer_;
  long long appended_ = 0;
  std::string write_error_;
};

// Step 4 of run_study: the pending samples evaluated in parallel and appended as they complete.
void evaluate_pending(const StudySpec& spec, const std::vector<long long>& pending,
                      const StudyRunOptions& options, BufferedRowWriter& sink) {
  std::optional<ProgressBar> progress;
  if (options.progress) progress.emplace(pending.size(), "study " + spec.name);
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  const auto count = static_cast<long long>(pending.size());
  std::atomic<bool> stopped{false};
  std::mutex report;
  long long done = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long long k = 0; k < count; ++k) {
    if (stopped.load()) continue;  // options.on_row asked to stop: no new sample
    sink.push(evaluate_row(spec, pending[static_cast<std::size_t>(k)]));
    sink.drain();
    if (progress) progress->advance();
    if (options.on_row) {
      const std::lock_guard<std::mutex> lock(report);
      if (!options.on_row(++done, count)) stopped.store(true);
    }
  }
  sink.drain();
  if (progress) progress->finish();
}

// Step 5 of run_study: the status counts and, when the shard is complete, the final table.
void finish_table(const std::filesystem::path& out, const StudyTableHeader& header,
                  const std::vector<StudyRow>& rows, StudyRunSummary& summary) {
  for (const auto& row : rows) count_status(row, summary);
  summary.complete = static_cast<long long>(rows.size()) == summary.shard_samples;
  if (summary.complete) {
    StudyTable table{header, rows};
    table.header.complete = true;
    write_study_table(out, table);  // sorted by index: the final file is deterministic
  }
}
}  // namespace

StudyRunSummary run_study(const StudySpec& spec, const std::filesystem::path& out,
                          const StudyRunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const StudyTableHeader header = study_table_header(spec, options.shard);
  StudyRunSummary summary;

  std::vector<StudyRow> rows;
  {
    StudyTableWriter writer(out, header);
    ResumePoint resume = resume_point(spec, out, options, writer, summary);
    rows = std::move(resume.rows);
    BufferedRowWriter sink(writer, rows, options.abort_after_rows);
    evaluate_pending(spec, resume.pending, options, sink);
    if (!sink.write_error().empty())
      throw ComputationError("writing " + out.string() + ": " + sink.write_error());
    summary.evaluated = sink.appended();
    writer.close();
  }

  finish_table(out, header, rows, summary);
  summary.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

StudyTable merge_study_tables(const std::vector<std::filesystem::path>& inputs) {
  if (inputs.empty()) throw InputError("", "inputs", "nothing to merge");
  StudyTable merged;
  std::map<long long, StudyRow> rows;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    StudyTable t;
    try {
      t = read_study_table(inputs[k]);
    } catch (const std::exception& e) {
      throw InputError(inputs[k], "", std::string("not a readable study table: ") + e.what());
    }
    if (k == 0) {
      merged.header = t.header;
    } else if (t.header.fingerprint != merged.header.fingerprint ||
               t.header.columns != merged.header.columns ||
               t.header.sample_count != merged.header.sample_count) {
      throw InputError(inputs[k], "",
                       "is a different study than " + inputs[0].string() + " (fingerprint " +
                           t.header.fingerprint + " vs " + merged.header.fingerprint + ")");
    }
    for (auto& row : t.rows) {
      auto [it, inserted] = rows.emplace(row.index, row);
      if (!inserted && !same_result(it->second, row)) {
        throw InputError(inputs[k], "",
                         "sample " + std::to_string(row.index) +
                             " differs from the same sample in another input");
      }
    }
  }
  for (auto& [index, row] : rows) merged.rows.push_back(std::move(row));
  merged.header.shard = "0/1";
  merged.header.complete = static_cast<long long>(merged.rows.size()) == merged.header.sample_count;
  return merged;
}

}  // namespace softdrone
