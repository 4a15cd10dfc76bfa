// Study throughput: kinematic designs evaluated per second (100-sample reach curves), alone and
// through the whole runner (OpenMP, HDF5 table appended and flushed as rows complete).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "softdrone/study/study_evaluator.hpp"
#include "softdrone/study/study_runner.hpp"
#include "softdrone/study/study_spec.hpp"

namespace {
namespace fs = std::filesystem;
using namespace softdrone;

// A Latin-hypercube study over the kinematic design space of Design 2 (every sample feasible
// or infeasible as it comes, like a real study).
fs::path write_study(int samples) {
  const fs::path dir =
      fs::temp_directory_path() / ("softdrone_bench_study_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path path = dir / ("lhs_" + std::to_string(samples) + ".json");
  nlohmann::json j = {
      {"name", "bench"},
      {"base_design", (fs::path(SOFTDRONE_SOURCE_DIR) / "geometry" / "design2.json").string()},
      {"model", "kinematic"},
      {"parameters",
       {{{"name", "segment_split.proximal"}, {"min", 0.2}, {"max", 0.6}},
        {{"name", "segment_split.distal"}, {"min", 0.1}, {"max", 0.35}},
        {{"name", "palm_width_m"}, {"min", 0.12}, {"max", 0.16}},
        {{"name", "joints[0].wedge_angle_deg"}, {"min", 60}, {"max", 90}},
        {{"name", "joints[1].wedge_angle_deg"}, {"min", 60}, {"max", 90}},
        {{"name", "joints[2].wedge_angle_deg"}, {"min", 20}, {"max", 40}}}},
      {"sampling", {{"method", "latin_hypercube"}, {"samples", samples}, {"seed", 1}}},
      {"metrics",
       {"workspace_m2", "longest_rigid_segment_m", "tendon_force_proxy_per_m",
        "closing_angle_deg"}},
      {"reach_at_deg", {0, 30, 60}},
      {"kinematic", {{"reach_samples", 100}}}};
  std::ofstream(path) << j.dump(2);
  return path;
}

void BM_KinematicEvaluation(benchmark::State& state) {
  const StudySpec spec = load_study(write_study(4096));
  long long i = 0, ok = 0;
  for (auto _ : state) {
    const Evaluation e = evaluate_sample(spec, i % spec.sample_count, Deadline::after(60));
    ok += e.status == RowStatus::ok;
    benchmark::DoNotOptimize(e.metrics.data());
    ++i;
  }
  state.counters["designs_per_s"] =
      benchmark::Counter(static_cast<double>(i), benchmark::Counter::kIsRate);
  state.counters["feasible_fraction"] = static_cast<double>(ok) / static_cast<double>(i);
}
BENCHMARK(BM_KinematicEvaluation);

// The whole runner: THREADS threads, every row appended to the HDF5 table and flushed.
void BM_KinematicStudyRun(benchmark::State& state) {
  const int samples = 20000;
  const StudySpec spec = load_study(write_study(samples));
  const fs::path out = fs::temp_directory_path() /
                       ("softdrone_bench_study_" + std::to_string(::getpid())) / "run.h5";
  StudyRunOptions options;
  options.progress = false;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    fs::remove(out);
    const StudyRunSummary s = run_study(spec, out, options);
    benchmark::DoNotOptimize(s.ok);
  }
  state.counters["designs_per_s"] =
      benchmark::Counter(static_cast<double>(samples) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_KinematicStudyRun)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
