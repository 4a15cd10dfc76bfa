// The reduced-order model against the full FEM on the shipped gripper
// (geometry/design2_scene.json, the default resolution), in one run (docs/rom.md):
//   BM_GripperNeighbourSolve/M: one gripper equilibrium warm-started from a neighbouring state
//     (the rest lengths alternate by 1 mm around the calibrated {190, 190, 208, 208} mm), on the
//     full FEM (M = 0) or on the reduced model (M = 1, without its certificate);
//   BM_RomCertificate: the full model's certificates of the four fingers' reduced answers;
//   BM_ReducedEvaluation/K: one evaluation of finger 0's hyper-reduced problem at its calibrated
//     answer: K = 0 the energy (with the gradient it caches for the line search), 1 the gradient
//     at a new point, 2 the Hessian.
// The reduced model is read from the file named by SOFTDRONE_BENCH_ROM (softdrone rom train
// geometry/design2_scene.json --out ROM.h5); without it the ROM benchmarks are skipped.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>

#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/rom/hyper_reduced_problem.hpp"
#include "softdrone/rom/reduced_model_file.hpp"
#include "softdrone/rom/reduced_scene.hpp"
#include "softdrone/scene/scene_file.hpp"

namespace softdrone {
namespace {

const FemScene& gripper() {
  static const FemScene scene =
      load_fem_scene(std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry/design2_scene.json");
  return scene;
}

const char* rom_path() {
  return std::getenv("SOFTDRONE_BENCH_ROM");
}

Eigen::VectorXd calibrated(int step) {
  return Eigen::Vector4d(0.190, 0.190, 0.208, 0.208) +
         Eigen::Vector4d::Constant(step % 2 ? 0.001 : 0.0);
}

void BM_GripperNeighbourSolve(benchmark::State& state) {
  const bool reduced_model = state.range(0) != 0;
  if (reduced_model && !rom_path()) {
    state.SkipWithError("set SOFTDRONE_BENCH_ROM to a ROM file of the shipped gripper");
    return;
  }
  std::unique_ptr<EquilibriumSolver> full;
  std::unique_ptr<ReducedScene> rom;
  if (reduced_model) {
    rom = std::make_unique<ReducedScene>(gripper(), read_reduced_model(rom_path()));
  } else {
    full = std::make_unique<EquilibriumSolver>(gripper());
  }
  auto solve = [&](int step) {
    return reduced_model ? rom->solve(calibrated(step)) : full->solve(calibrated(step));
  };
  if (!solve(0).converged()) state.SkipWithError("the calibrated state did not converge");
  int step = 1, failed = 0;
  double iterations = 0.0;
  for (auto _ : state) {
    const SolveSummary s = solve(step++);
    failed += s.converged() ? 0 : 1;
    iterations += s.iterations;
  }
  state.counters["failed"] = failed;
  state.counters["iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_GripperNeighbourSolve)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RomCertificate(benchmark::State& state) {
  if (!rom_path()) {
    state.SkipWithError("set SOFTDRONE_BENCH_ROM to a ROM file of the shipped gripper");
    return;
  }
  ReducedScene rom(gripper(), read_reduced_model(rom_path()));
  for (auto _ : state) {
    state.PauseTiming();
    rom.solve(calibrated(0));
    state.ResumeTiming();
    benchmark::DoNotOptimize(rom.certificates());
  }
}
BENCHMARK(BM_RomCertificate)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReducedEvaluation(benchmark::State& state) {
  if (!rom_path()) {
    state.SkipWithError("set SOFTDRONE_BENCH_ROM to a ROM file of the shipped gripper");
    return;
  }
  ReducedScene rom(gripper(), read_reduced_model(rom_path()));
  rom.solve(calibrated(0));
  const HyperReducedProblem& problem = rom.finger().problem();
  const Eigen::VectorXd q = problem.project(rom.finger_positions(rom.num_bodies() - 1));
  Eigen::VectorXd g, shifted = q;
  LowRankHessian h;
  for (auto _ : state) {
    if (state.range(0) == 0) benchmark::DoNotOptimize(problem.energy(q));
    if (state.range(0) == 1) {
      shifted[0] += 1e-12;  // a point the cache has not seen
      benchmark::DoNotOptimize(problem.gradient(shifted, g));
    }
    if (state.range(0) == 2) problem.hessian(q, false, false, h);
  }
}
BENCHMARK(BM_ReducedEvaluation)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
}  // namespace softdrone

BENCHMARK_MAIN();
