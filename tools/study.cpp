// softdrone study run|merge|summary: design studies (lib/softdrone/study).
//   study run STUDY.json --out FILE.h5 [--shard K/N] [--threads T] [--json]
//   study merge A.h5 B.h5 ... --out FILE.h5 [--json]
//   study summary FILE.h5 --out DIR [--json]
#include <cstdlib>
#include <iostream>
#include <memory>

#include "softdrone/io/input_error.hpp"
#include "softdrone/study/study_runner.hpp"
#include "softdrone/study/study_spec.hpp"
#include "softdrone/study/study_summary.hpp"
#include "softdrone/study/study_table.hpp"
#include "subcommand.hpp"

namespace softdrone::cli {
namespace {

nlohmann::json run_json(const StudyRunSummary& s, const std::string& out,
                        const std::string& shard) {
  return {{"status", s.complete ? "complete" : "incomplete"},
          {"table", out},
          {"shard", shard},
          {"shard_samples", s.shard_samples},
          {"existing_rows", s.existing},
          {"evaluated_rows", s.evaluated},
          {"ok", s.ok},
          {"infeasible", s.infeasible},
          {"timeout", s.timeout},
          {"failed", s.failed},
          {"time_s", s.time_s}};
}

Action setup(CLI::App& app) {
  app.require_subcommand(1);
  struct Args {
    std::string study, out, shard = "0/1";
    int threads = 0;
    bool json = false;
    std::vector<std::string> roms;
    std::vector<std::string> inputs;
    std::string merge_out;
    bool merge_json = false;
    std::string table, summary_out;
    bool summary_json = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* run =
      app.add_subcommand("run", "Evaluate a study's samples into an HDF5 table (resumable)");
  run->add_option("STUDY", a->study, "Study file (JSON)")->required();
  run->add_option("--out", a->out,
                  "Result table (HDF5); an existing table of the same study is resumed")
      ->required();
  run->add_option("--shard", a->shard, "Evaluate only samples i with i % N == K (0 <= K < N)");
  run->add_option("--threads", a->threads, "OpenMP threads (0: default)")
      ->check(CLI::Range(0, 1024));
  run->add_option("--rom", a->roms,
                  "Grasp studies: reduced model of a soft trial's finger (repeatable, one per "
                  "finger, e.g. per modulus; or auto: each finger's grasp model, trained once; "
                  "instead of the study's \"grasp\": {\"rom\"}; docs/grasping.md)");
  run->add_flag("--json", a->json, "Print one JSON object on stdout");

  CLI::App* merge = app.add_subcommand("merge", "Merge shard tables of one study into one table");
  merge->add_option("INPUTS", a->inputs, "Shard tables (HDF5)")->required();
  merge->add_option("--out", a->merge_out, "Merged table (HDF5)")->required();
  merge->add_flag("--json", a->merge_json, "Print one JSON object on stdout");

  CLI::App* summary =
      app.add_subcommand("summary", "CSV, Pareto front, heat map and reference designs");
  summary->add_option("TABLE", a->table, "Study table (HDF5)")->required();
  summary->add_option("--out", a->summary_out, "Output folder")->required();
  summary->add_flag("--json", a->summary_json, "Print one JSON object on stdout");

  return [a, run, merge, summary]() {
    if (run->parsed()) {
      const StudyShard shard = StudyShard::parse("--shard", a->shard);
      StudySpec spec = load_study(a->study);
      if (!a->roms.empty())
        use_grasp_roms(spec, std::vector<std::filesystem::path>(a->roms.begin(), a->roms.end()));
      StudyRunOptions options;
      options.shard = shard;
      options.threads = a->threads;
      // Test hook (tests/study): simulate a kill after this many rows.
      if (const char* abort = std::getenv("SOFTDRONE_STUDY_ABORT_AFTER_ROWS")) {
        options.abort_after_rows = std::atoll(abort);
      }
      const StudyRunSummary s = run_study(spec, a->out, options);
      const nlohmann::json out = run_json(s, a->out, shard.to_string());
      if (a->json) {
        print_json(out);
      } else {
        std::cout << spec.name << " (" << to_string(spec.model) << ", shard " << shard.to_string()
                  << "): " << s.shard_samples << " samples, " << s.existing << " already present, "
                  << s.evaluated << " evaluated; " << s.ok << " ok, " << s.infeasible
                  << " infeasible, " << s.timeout << " timeout, " << s.failed << " failed; "
                  << s.time_s << " s -> " << a->out << "\n";
      }
      return s.complete ? 0 : 1;
    }
    if (merge->parsed()) {
      std::vector<std::filesystem::path> inputs(a->inputs.begin(), a->inputs.end());
      const StudyTable merged = merge_study_tables(inputs);
      write_study_table(a->merge_out, merged);
      const nlohmann::json out = {{"status", merged.header.complete ? "complete" : "incomplete"},
                                  {"table", a->merge_out},
                                  {"rows", merged.rows.size()},
                                  {"sample_count", merged.header.sample_count}};
      if (a->merge_json) {
        print_json(out);
      } else {
        std::cout << "merged " << inputs.size() << " tables: " << merged.rows.size() << " of "
                  << merged.header.sample_count << " samples -> " << a->merge_out << "\n";
      }
      return 0;
    }
    const nlohmann::json report = write_study_summary(a->table, a->summary_out);
    if (a->summary_json) {
      print_json(report);
    } else {
      std::cout << "summary of " << a->table << " written to " << a->summary_out
                << " (rows.csv, pareto.csv/png, heat_map.png, summary.json, summary.md)\n";
    }
    return 0;
  };
}

const Registrar registrar("study", "Design studies: run (resumable, sharded), merge, summary",
                          setup);
}  // namespace
}  // namespace softdrone::cli
