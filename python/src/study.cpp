// softdrone.study: run(study, out, ...) evaluates a study file into its HDF5 table (`softdrone
// study run`), with a progress callback; read_table(path) returns a table as numpy columns.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>

#include "bindings.hpp"
#include "interrupt.hpp"
#include "softdrone/study/study_runner.hpp"
#include "softdrone/study/study_spec.hpp"
#include "softdrone/study/study_table.hpp"

namespace softdrone::python {
namespace {

py::dict summary_dict(const StudyRunSummary& s, const std::filesystem::path& out,
                      const StudyShard& shard) {
  py::dict d;
  d["status"] = s.complete ? "complete" : "incomplete";
  d["table"] = out.string();
  d["shard"] = shard.to_string();
  d["shard_samples"] = s.shard_samples;
  d["existing_rows"] = s.existing;
  d["evaluated_rows"] = s.evaluated;
  d["ok"] = s.ok;
  d["infeasible"] = s.infeasible;
  d["timeout"] = s.timeout;
  d["failed"] = s.failed;
  d["time_s"] = s.time_s;
  return d;
}

// PROGRESS(done, pending) after each row, with the GIL; False or an exception stops the run.
py::dict run(const std::filesystem::path& study, const std::filesystem::path& out,
             const std::string& shard_text, int threads,
             const std::optional<py::function>& progress) {
  StudyRunOptions options;
  options.shard = StudyShard::parse("shard", shard_text);
  options.threads = threads;
  options.progress = false;
  const StudySpec spec = load_study(study);
  std::optional<py::error_already_set> callback_error;
  const StudyRunSummary s = run_interruptible([&](std::function<bool()> cancel) {
    options.on_row = [&](long long done, long long pending) {
      if (cancel()) return false;
      if (!progress) return true;
      const py::gil_scoped_acquire gil;
      try {
        return !(*progress)(done, pending).is(py::bool_(false));
      } catch (py::error_already_set& e) {
        callback_error = std::move(e);
        return false;
      }
    };
    return run_study(spec, out, options);
  });
  if (callback_error) throw *callback_error;
  return summary_dict(s, out, options.shard);
}

py::dict read_table(const std::filesystem::path& path) {
  const StudyTable t = read_study_table(path);
  const auto rows = static_cast<py::ssize_t>(t.rows.size());
  const auto columns = static_cast<py::ssize_t>(t.header.columns.size());
  py::array_t<long long> index(rows);
  py::array_t<double> time_s(rows), values({rows, columns});
  py::list status, reason;
  auto v = values.mutable_unchecked<2>();
  for (py::ssize_t r = 0; r < rows; ++r) {
    const StudyRow& row = t.rows[static_cast<std::size_t>(r)];
    index.mutable_at(r) = row.index;
    time_s.mutable_at(r) = row.time_s;
    status.append(to_string(row.status));
    reason.append(row.reason);
    for (py::ssize_t c = 0; c < columns; ++c) v(r, c) = row.values[static_cast<std::size_t>(c)];
  }
  py::dict d;
  d["name"] = t.header.name;
  d["model"] = t.header.model;
  d["columns"] = t.header.columns;
  d["parameter_count"] = t.header.parameter_count;
  d["sample_count"] = t.header.sample_count;
  d["complete"] = t.header.complete;
  d["index"] = index;
  d["status"] = status;
  d["reason"] = reason;
  d["time_s"] = time_s;
  d["values"] = values;
  return d;
}

}  // namespace

void bind_study(py::module_& m) {
  py::module_ study = m.def_submodule("study", "Design studies (docs/study.md)");
  study.def("run", &run, py::arg("study"), py::arg("out"), py::arg("shard") = "0/1",
            py::arg("threads") = 0, py::arg("progress") = py::none(),
            "Evaluates the study file's samples into the HDF5 table OUT (an existing table of "
            "the same study is resumed). PROGRESS(done, pending) is called after each row; "
            "returning False stops (the table stays resumable), an exception stops and is "
            "raised. Releases the GIL; Ctrl-C stops starting samples and raises "
            "KeyboardInterrupt. Returns the summary of `softdrone study run --json`.");
  study.def("read_table", &read_table, py::arg("path"),
            "A study table: name, model, columns, parameter_count, sample_count, complete, "
            "index (R,) int64, status and reason (R lists), time_s (R,), values (R, C) float64 "
            "(parameters then metrics, NaN where not computed)");
}

}  // namespace softdrone::python
