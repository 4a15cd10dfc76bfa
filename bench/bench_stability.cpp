// Theorem 2 numerics: one closed-form bounds evaluation and one 20 s closed-loop simulation
// (attitude and coupled), for the pre-prototype gains with a half-soft load; the FEM load
// torque curve of the Design 2 gripper over 31 angles (geometry/design2_scene.json, its default
// resolution).
#include <benchmark/benchmark.h>

#include "softdrone/control/load_torque_fem.hpp"
#include "softdrone/control/planar_simulation.hpp"
#include "softdrone/control/theorem2_analysis.hpp"
#include "softdrone/scene/scene_file.hpp"

namespace softdrone {
namespace {

PlanarParams preprototype() {
  PlanarParams p;
  p.k_v = 5.6;
  p.k_r = 8.81;
  p.k_omega = 2.54;
  p.mass = 1.0;
  p.inertia = 0.08;
  p.m_L = 0.02;
  return p;
}

void BM_BoundsEvaluation(benchmark::State& state) {
  const PlanarParams p = preprototype();
  const ScaledLoad load(p.m_L, 0.5, p.gravity);
  Theorem2Setup setup;
  setup.params = p;
  setup.theta_d = 0.4;
  setup.simulate = false;  // closed forms, theta_eq root and the (6.26)-(6.27) check only
  for (auto _ : state) {
    const Theorem2Report r = analyze_theorem2(setup, load);
    benchmark::DoNotOptimize(r.theta_eq.theta);
  }
}
BENCHMARK(BM_BoundsEvaluation)->Unit(benchmark::kMicrosecond);

void BM_Simulate20s(benchmark::State& state) {
  const PlanarParams p = preprototype();
  const ScaledLoad load(p.m_L, 0.5, p.gravity);
  const bool coupled = state.range(0) != 0;
  const PlanarClosedLoop loop(p, load, coupled ? PlanarLoop::coupled : PlanarLoop::attitude, 0.4);
  SimulationOptions o;
  o.duration = 20.0;
  const PlanarState x0{-0.2, 0.0, coupled ? velocity_error_for_theta_d(p, 0.4) : 0.0, 0.0};
  long steps = 0;
  for (auto _ : state) {
    const PlanarSimulation sim = simulate_planar(loop, x0, o);
    steps = sim.accepted_steps;
    benchmark::DoNotOptimize(sim.energy_residual);
  }
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_Simulate20s)->Arg(0)->Arg(1)->ArgName("coupled")->Unit(benchmark::kMillisecond);

void BM_FemTorqueCurveDesign2(benchmark::State& state) {
  const FemScene scene =
      load_fem_scene(std::string(SOFTDRONE_SOURCE_DIR) + "/geometry/design2_scene.json");
  FemLoadOptions o;
  o.angles = 31;
  double residual = 0.0;
  for (auto _ : state) {
    const FemTorqueCurve c = fem_load_torque_curve(scene, o);
    residual = c.max_torque_balance_error;
    if (!c.converged) state.SkipWithError(c.worst_status.c_str());
    benchmark::DoNotOptimize(c.torque.data());
  }
  state.counters["torque_balance_error"] = residual;
}
BENCHMARK(BM_FemTorqueCurveDesign2)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace softdrone

BENCHMARK_MAIN();
