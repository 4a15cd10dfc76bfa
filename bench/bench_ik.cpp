// Approach (C2) plus grasp IK for the Design 2 gripper (geometry/design2_scene.json, default
// resolution) with Ipopt; counters: optimizer iterations and equilibrium solves per run.
// Run: build/bench/bench_ik --benchmark_repetitions=3 (figures in docs/benchmarks_ik.md).
#include <benchmark/benchmark.h>

#include "fem/fem_scene.hpp"
#include "geometry/finger_design.hpp"
#include "ik/fem_fingertip_model.hpp"
#include "ik/kinematic_gripper_model.hpp"
#include "ik/tendon_ik.hpp"

namespace {

using namespace softdrone;

ik::IkProblem problem(const FingerDesign& d, ik::IkObjective c, const Eigen::Vector3d& o) {
  ik::IkProblem p;
  p.objective = c;
  p.target = o;
  p.initial_rest_lengths = Eigen::Vector4d(0.190, 0.190, 0.208, 0.208);
  p.lower = Eigen::Vector4d::Constant(d.tendons.rest_length_min);
  p.upper = Eigen::Vector4d::Constant(d.tendons.rest_length_max);
  return p;
}

template <class Model>
void run(benchmark::State& state, Model& model, const FingerDesign& d) {
  int iterations = 0, solves = 0;
  for (auto _ : state) {
    const ik::IkResult a =
        ik::solve_tendon_ik(model, problem(d, ik::IkObjective::approach_c2, {0.05, 0.0, -0.15}));
    ik::IkProblem g = problem(d, ik::IkObjective::grasp, {0.0, 0.0, -0.15});
    g.initial_rest_lengths = a.rest_lengths;
    const ik::IkResult r = ik::solve_tendon_ik(model, g);
    iterations = a.iterations + r.iterations;
    solves = a.solves + r.solves;
    if (!a.converged() || !r.converged()) state.SkipWithError("IK did not converge");
  }
  state.counters["iterations"] = iterations;
  state.counters["equilibrium_solves"] = solves;
}

void BM_ApproachAndGraspIkDesign2Fem(benchmark::State& state) {
  const FingerDesign d = load_finger_design(SOFTDRONE_SOURCE_DIR "/geometry/design2.json");
  ik::FemFingertipModel model(load_fem_scene(SOFTDRONE_SOURCE_DIR "/geometry/design2_scene.json"));
  run(state, model, d);
}
BENCHMARK(BM_ApproachAndGraspIkDesign2Fem)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_ApproachAndGraspIkKinematic(benchmark::State& state) {
  const FingerDesign d = load_finger_design(SOFTDRONE_SOURCE_DIR "/geometry/design2.json");
  ik::KinematicGripperModel model(d, ik::TendonCoupling::thesis_default(4));
  run(state, model, d);
}
BENCHMARK(BM_ApproachAndGraspIkKinematic)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
