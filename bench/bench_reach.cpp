// Reach metrics (docs/benchmarks_reach.md): kinematic reach samples per second on one core
// (target >= 1e6) and whole-design evaluations per second for studies (target >= 1e4 with
// 100-sample curves).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/metrics/fem_reach.hpp"
#include "softdrone/metrics/kinematic_reach.hpp"

namespace softdrone {
namespace {
const std::filesystem::path kDesign2 =
    std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry" / "design2.json";

const KinematicFinger& design2() {
  static const KinematicFinger f = kinematic_finger(load_finger_design(kDesign2));
  return f;
}

// One design, full curve: contact search, SAMPLES reach samples and the swept area.
void BM_KinematicReachCurve(benchmark::State& state) {
  KinematicFinger f = design2();
  KinematicReachOptions o;
  o.samples = static_cast<int>(state.range(0));
  o.gradients = state.range(1) != 0;
  double sink = 0.0;
  int i = 0;
  for (auto _ : state) {
    f.palm_width = 0.14 + 1e-6 * (i++ % 64);  // a new design each time (no caching possible)
    const auto r = kinematic_reach(f, o);
    sink += r.workspace + r.reach.back();
    benchmark::DoNotOptimize(sink);
  }
  state.counters["designs_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * static_cast<double>(o.samples),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_KinematicReachCurve)
    ->ArgNames({"samples", "gradients"})
    ->Args({100, 0})
    ->Args({100, 1})
    ->Args({1000, 0});

// Single reach evaluations at arbitrary s (four sin/cos pairs each), with and without gradient.
void BM_ReachAt(benchmark::State& state) {
  const KinematicFinger f = design2();
  const bool gradient = state.range(0) != 0;
  KinematicVector g;
  double s = 0.0, sink = 0.0;
  for (auto _ : state) {
    s += 0.000731;
    if (s > 1.0) s -= 1.0;
    sink += gradient ? reach_at(f, s, &g) + g[0] : reach_at(f, s);
    benchmark::DoNotOptimize(sink);
  }
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ReachAt)->ArgNames({"gradient"})->Arg(0)->Arg(1);

// The FEM reach sweep (issue 5 target: 30 continuation steps of one Design 2 finger at the
// default mesh resolution in <= 1 s). Meshing is done once outside the timing; the sweep stops
// early at fingertip contact. Arguments: steps, the predictor (0 none, 1 secant after the first
// step, 2 actuator-Jacobian tangent), the Newton tolerance as -log10 (9: the solver default),
// the end flexor rest length in 0.1 mm (0: the design's rest_length_min_m, 0.15 m), and
// self-contact (1, the default; 0: off, when the sweep to 0.15 m fails near 0.174 m as a cutout's
// faces pass through each other, docs/reach.md), the intermediate tolerance, and the low-rank
// tendon split of the Newton solver (1, the default; 0: factorise the full Hessian).
void BM_FemReachSweep(benchmark::State& state) {
  static const FingerDesign design = load_finger_design(kDesign2);
  static const FingerMesh mesh = mesh_finger(design);
  FemReachOptions o;
  o.steps = static_cast<int>(state.range(0));
  o.tangent_predictor = state.range(1) != 0;  // 1: tangent (Jacobian) then secant; 2: tangent
  o.secant_predictor = state.range(1) != 2;
  o.flexor_rest_length_end = 1e-4 * static_cast<double>(state.range(3));
  o.solver.tolerance = std::pow(10.0, -static_cast<double>(state.range(2)));
  o.self_contact.enabled = state.range(4) != 0;
  // Intermediate tolerance as -log10 (0: all equilibria to the tolerance above).
  o.intermediate_tolerance =
      state.range(5) > 0 ? std::pow(10.0, -static_cast<double>(state.range(5))) : 0.0;
  o.solver.low_rank_tendons = state.range(6) != 0;
  o.verbose = std::getenv("SOFTDRONE_BENCH_VERBOSE") != nullptr;  // per-step log on stderr
  FemReachResult r;
  for (auto _ : state) {
    r = fem_reach(design, mesh, o);
    benchmark::DoNotOptimize(r.workspace);
  }
  state.counters["equilibria"] = static_cast<double>(r.steps.size());
  state.counters["nodes"] = static_cast<double>(mesh.mesh.nodes.rows());
  state.counters["newton_its"] = r.newton_iterations;
  state.counters["its_per_step"] = r.steps.size() > 1
                                       ? (r.newton_iterations - r.steps.front().newton_iterations) /
                                             static_cast<double>(r.steps.size() - 1)
                                       : 0.0;
  state.counters["solves"] = r.solves;
  state.counters["predictors"] = r.predictor_solves;
  state.counters["secants"] = r.secant_predictions;
  state.counters["joint1_deg"] = r.final_joint1 * 180.0 / 3.141592653589793;
  state.counters["contact_pairs"] = r.contact_candidates;
  state.counters["path_mm"] = r.max_path_distance * 1e3;
  state.counters["end_mm"] = r.steps.empty() ? 0.0 : r.steps.back().flexor_rest_length * 1e3;
  state.SetLabel(std::string(to_string(r.status)) + "/" + to_string(r.stop_reason));
}
BENCHMARK(BM_FemReachSweep)
    ->ArgNames({"steps", "predictor", "tol", "end_0.1mm", "contact", "mid_tol", "low_rank"})
    ->Args({30, 1, 9, 0, 1, 0, 1})
    ->Args({30, 1, 9, 0, 1, 3, 1})
    ->Args({30, 1, 9, 0, 1, 3, 0})
    ->Args({30, 1, 9, 0, 1, 4, 1})
    ->Args({30, 1, 9, 0, 1, 6, 1})
    ->Args({30, 0, 9, 0, 1, 0, 1})
    ->Args({30, 1, 9, 1770, 1, 0, 1})
    ->Args({30, 1, 9, 0, 0, 0, 1})
    ->Args({30, 1, 9, 1770, 0, 0, 1})
    ->Args({30, 1, 9, 1770, 0, 0, 0})
    ->Args({30, 2, 9, 1770, 0, 0, 1})
    ->Args({30, 0, 9, 1770, 0, 0, 1})
    ->Args({30, 1, 6, 1770, 0, 0, 1})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace softdrone

BENCHMARK_MAIN();
