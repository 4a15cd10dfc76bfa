// FEM benchmarks (docs/benchmarks_fem.md): quasi-static solves from rest to 1e-9 of the load.
//   BM_BoxUnderGravity/1: 0.2 x 0.02 x 0.025 m box, 40 x 4 x 5 cells, 6 tets per cell (1230
//     nodes), Dragon Skin 30, clamped at x = 0 by pins, gravity; target <= 40 ms.
//   BM_BoxUnderGravity/2: the same at 80 x 8 x 10 cells (7371 nodes); target <= 600 ms.
//   BM_BoxSetup/N: building the model (sparsity pattern, CHOLMOD symbolic analysis), once per mesh.
//   BM_Design2Scene/F: geometry/design2_scene.json with F fingers (1, or 4 in parallel).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "fem/equilibrium_solver.hpp"
#include "fem/fem_scene.hpp"
#include "mesh/structured_box_mesh.hpp"

namespace softdrone {
namespace {

FemScene box_scene(int scale) {
  FemScene scene;
  FemBody body;
  body.mesh = structured_box_mesh({0.2, 0.02, 0.025}, {40 * scale, 4 * scale, 5 * scale});
  for (int i = 0; i < body.mesh.nodes.rows(); ++i)
    if (body.mesh.nodes(i, 0) == 0.0) body.pins.push_back(i);
  body.fingertips = {static_cast<int>(body.mesh.nodes.rows()) - 1};
  scene.bodies.push_back(std::move(body));
  scene.pin_stiffness = 1e6;
  scene.solver.tolerance = 1e-9;
  return scene;
}

void BM_BoxUnderGravity(benchmark::State& state) {
  EquilibriumSolver solver(box_scene(static_cast<int>(state.range(0))));
  for (auto _ : state) {
    const SolveSummary s = solver.solve(Eigen::VectorXd());
    if (!s.converged()) state.SkipWithError(s.report().c_str());
    state.counters["newton_iterations"] = s.iterations;
  }
  state.counters["nodes"] = solver.num_nodes();
}
BENCHMARK(BM_BoxUnderGravity)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BoxSetup(benchmark::State& state) {
  const FemScene scene = box_scene(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    EquilibriumSolver solver(scene);
    benchmark::DoNotOptimize(solver.num_nodes());
  }
}
BENCHMARK(BM_BoxSetup)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Design2Scene(benchmark::State& state) {
  FemScene scene =
      load_fem_scene(std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry/design2_scene.json");
  if (state.range(0) < static_cast<long>(scene.bodies.size()))
    scene.bodies.resize(static_cast<std::size_t>(state.range(0)));
  EquilibriumSolver solver(scene);
  for (auto _ : state) {
    const SolveSummary s = solver.solve(scene.rest_lengths);
    if (!s.converged()) state.SkipWithError(s.report().c_str());
    state.counters["newton_iterations"] = s.iterations;
  }
  state.counters["nodes"] = solver.num_nodes();
}
BENCHMARK(BM_Design2Scene)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace softdrone

BENCHMARK_MAIN();
