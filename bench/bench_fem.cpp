// FEM benchmarks (BENCHMARKS.md, docs/fem.md): quasi-static solves from rest to 1e-9 of the load.
//   BM_BoxUnderGravity/1: 0.2 x 0.02 x 0.025 m box, 40 x 4 x 5 cells, 6 tets per cell (1230
//     nodes), Dragon Skin 30, clamped at x = 0 by pins, gravity; target <= 40 ms.
//   BM_BoxUnderGravity/2: the same at 80 x 8 x 10 cells (8019 nodes); target <= 600 ms.
//     Third argument: 1 = factors of >= 5e8 flops split in two halves and a separator,
//     factorised on two threads (SchurSplitSolver; the default, the 8019-node box only), 0 = one
//     CHOLMOD factor.
//   BM_BoxSetup/N: building the model (sparsity pattern, CHOLMOD symbolic analysis), once per mesh.
//   BM_Design2Scene/F/R/L: geometry/design2_scene.json with F fingers (1, or 4 in parallel);
//     L = 1: the factor of K without the tendons' rank-one terms and Woodbury (default), L = 0:
//     the factor of the full Hessian (NewtonOptions::low_rank_tendons).
//   BM_Design2Continuation/R: 10 warm-started solves of one finger, the flexors shortened 1 mm
//   each. R = 1: inexact Newton with the lagged factor (default); R = 0: plain Newton.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <limits>

#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/mesh/structured_box_mesh.hpp"
#include "softdrone/scene/scene_file.hpp"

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

void record(benchmark::State& state, const SolveSummary& s) {
  if (!s.converged()) state.SkipWithError(s.report().c_str());
  state.counters["newton_iterations"] = s.iterations;
  state.counters["factorizations"] = s.factorizations;
  state.counters["cg_iterations"] = s.pcg_iterations;
}

// Times solves from rest, each with a fresh solver (built untimed), so that no factor is
// carried between repetitions.
void time_solves_from_rest(benchmark::State& state, const FemScene& scene) {
  for (auto _ : state) {
    state.PauseTiming();
    EquilibriumSolver solver(scene);
    state.ResumeTiming();
    record(state, solver.solve(scene.rest_lengths));
    state.counters["nodes"] = solver.num_nodes();
  }
}

// Second argument: 1 = inexact Newton with the lagged factor (the default), 0 = plain Newton;
// third: the split of large factors (1, the default) or one factor (0).
void BM_BoxUnderGravity(benchmark::State& state) {
  FemScene scene = box_scene(static_cast<int>(state.range(0)));
  scene.solver.reuse_factorization = state.range(1) != 0;
  if (state.range(2) == 0)
    scene.solver.split_factorization_min_flops = std::numeric_limits<double>::infinity();
  time_solves_from_rest(state, scene);
}
BENCHMARK(BM_BoxUnderGravity)
    ->Args({1, 1, 1})
    ->Args({1, 0, 1})
    ->Args({2, 1, 1})
    ->Args({2, 0, 1})
    ->Args({2, 1, 0})
    ->Args({2, 0, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_BoxSetup(benchmark::State& state) {
  const FemScene scene = box_scene(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    EquilibriumSolver solver(scene);
    benchmark::DoNotOptimize(solver.num_nodes());
  }
}
BENCHMARK(BM_BoxSetup)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

FemScene design2_scene(long fingers, bool reuse, bool low_rank = true, bool split = true) {
  FemScene scene =
      load_fem_scene(std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry/design2_scene.json");
  if (fingers < static_cast<long>(scene.bodies.size()))
    scene.bodies.resize(static_cast<std::size_t>(fingers));
  scene.solver.reuse_factorization = reuse;
  scene.solver.low_rank_tendons = low_rank;
  if (!split) scene.solver.split_factorization_min_flops = std::numeric_limits<double>::infinity();
  return scene;
}

// Args: fingers (1, or 4 in parallel), lagged factor (1) or plain Newton (0), low-rank tendons
// (1) or the full Hessian's factor (0), the split factor (1, default; a P2 finger's factor
// qualifies) or one CHOLMOD factor (0); from rest.
void BM_Design2Scene(benchmark::State& state) {
  time_solves_from_rest(state, design2_scene(state.range(0), state.range(1) != 0,
                                             state.range(2) != 0, state.range(3) != 0));
}
BENCHMARK(BM_Design2Scene)
    ->ArgsProduct({{1, 4}, {1, 0}, {1, 0}, {1, 0}})
    ->MeasureProcessCPUTime()  // four fingers run on worker threads
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// A continuation as the IK, reach sweep and simulator run it: one Design 2 finger, the flexor
// group shortened by 1 mm per step for 10 steps, each solve warm-started from the last
// equilibrium. Reported time: the 10 solves. Args: lagged factor (1) or plain Newton (0),
// low-rank tendons (1) or not (0).
void BM_Design2Continuation(benchmark::State& state) {
  const FemScene scene = design2_scene(1, state.range(0) != 0, state.range(1) != 0);
  for (auto _ : state) {
    state.PauseTiming();
    EquilibriumSolver solver(scene);
    Eigen::VectorXd l = scene.rest_lengths;
    if (!solver.solve(l).converged()) state.SkipWithError("initial solve");
    state.ResumeTiming();
    int iterations = 0, factorizations = 0, cg = 0;
    for (int step = 0; step < 10; ++step) {
      l[0] -= 0.001;
      const Eigen::MatrixXd warm = solver.positions();
      const SolveSummary s = solver.solve(l, Eigen::Isometry3d::Identity(), &warm);
      if (!s.converged()) state.SkipWithError(s.report().c_str());
      iterations += s.iterations, factorizations += s.factorizations, cg += s.pcg_iterations;
    }
    state.counters["newton_iterations"] = iterations;
    state.counters["factorizations"] = factorizations;
    state.counters["cg_iterations"] = cg;
  }
}
BENCHMARK(BM_Design2Continuation)
    ->ArgsProduct({{1, 0}, {1, 0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace softdrone

BENCHMARK_MAIN();
