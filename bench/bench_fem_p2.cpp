// Element order 1 vs 2 on one Design 2 finger (docs/fem.md "Element order"): the scene of
// geometry/design2_scene.json (tendons at their calibrated rest lengths, gravity) with finger 0
// only, at edge length E um and element order O, solved from rest to 1e-9 with a fresh solver
// per repetition (built untimed).
//   BM_Design2FingerOrder/O/E: O = 1 linear tets, 2 10-node tets.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/scene/scene_file.hpp"

namespace softdrone {
namespace {

FemScene design2_finger(long order, long edge_um) {
  const std::filesystem::path design =
      std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry/design2.json";
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("bench_fem_p2_" + std::to_string(edge_um) + "_" + std::to_string(order) + ".json");
  std::ofstream(path) << R"({"mesh": {"design": ")" << design.string() << R"(", "edge_length_m": )"
                      << static_cast<double>(edge_um) * 1e-6
                      << R"(, "fingers": [0]}, "pins": "mount", "pin_stiffness": 1.0e6,
 "tendons": {"routing": "design", "stiffness": 1.0e4, "smoothing": 0.0,
             "rest_lengths": [0.190, 0.190, 0.208, 0.208]},
 "gravity": [0, 0, -9.81], "solver": {"tolerance": 1e-9, "max_iterations": 100},
 "element_order": )" << order
                      << "}";
  return load_fem_scene(path);
}

void BM_Design2FingerOrder(benchmark::State& state) {
  const FemScene scene = design2_finger(state.range(0), state.range(1));
  for (auto _ : state) {
    state.PauseTiming();
    EquilibriumSolver solver(scene);
    state.ResumeTiming();
    const SolveSummary s = solver.solve(scene.rest_lengths);
    if (!s.converged()) state.SkipWithError(s.report().c_str());
    state.counters["nodes"] = solver.num_nodes();
    state.counters["newton_iterations"] = s.iterations;
    state.counters["factorizations"] = s.factorizations;
    state.counters["cg_iterations"] = s.pcg_iterations;
  }
}
BENCHMARK(BM_Design2FingerOrder)
    ->Args({1, 4000})
    ->Args({2, 8000})
    ->Args({2, 4000})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace softdrone

BENCHMARK_MAIN();
