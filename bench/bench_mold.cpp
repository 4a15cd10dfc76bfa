// Mold export for a finger design: the booleans, the checks and the lay-flat (no file I/O).
// Target (issue 9): Design 2 in at most 10 s on the 2-core CI machine.
#include <benchmark/benchmark.h>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/mold/mold.hpp"

namespace {

void bench_make_mold(benchmark::State& state, const char* design_file) {
  const softdrone::FingerDesign design = softdrone::load_finger_design(
      std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry" / design_file);
  for (auto _ : state) {
    const softdrone::Mold mold = softdrone::make_mold(design, softdrone::MoldOptions{});
    if (!mold.valid) state.SkipWithError(mold.status.c_str());
    benchmark::DoNotOptimize(mold.silicone_volume);
  }
}

BENCHMARK_CAPTURE(bench_make_mold, design2, "design2.json")
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(false);

}  // namespace

BENCHMARK_MAIN();
