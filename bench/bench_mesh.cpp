// Meshing one Design 2 finger with CGAL Mesh_3 at the default options (tendon features,
// perturbation and exudation; no file I/O). Target (issue 2): at most 2 s on the 2-core machine.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/mesh/cgal_finger_mesher.hpp"

namespace {

void bench_mesh_finger(benchmark::State& state, const char* design_file, bool optimize) {
  const softdrone::FingerDesign design = softdrone::load_finger_design(
      std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry" / design_file);
  softdrone::MeshingOptions options;
  options.optimize = optimize;
  for (auto _ : state) {
    const softdrone::FingerMesh mesh = softdrone::mesh_finger(design, options);
    state.counters["nodes"] = static_cast<double>(mesh.mesh.nodes.rows());
    state.counters["tets"] = static_cast<double>(mesh.mesh.tets.rows());
    benchmark::DoNotOptimize(mesh.mesh.nodes.data());
  }
}

BENCHMARK_CAPTURE(bench_mesh_finger, design2_default, "design2.json", true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(bench_mesh_finger, design2_no_perturb, "design2.json", false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
