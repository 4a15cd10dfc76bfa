// Approach (C2) plus grasp IK for the Design 2 gripper (geometry/design2_scene.json, default
// resolution) as plan-grasp runs them: both from the calibrated lengths (Sec. 4.2), the approach
// with the target ahead of the palm, the grasp with it below the palm (targets and why in
// BENCHMARKS.md). Counters: optimizer iterations, equilibrium solves (failed ones separately),
// Newton iterations (worst body, summed over solves), and the wall time in equilibrium solves
// and in dY/dl. Meshing and the FEM model set-up (CHOLMOD analysis) are not timed. Arguments of
// the FEM case: method (0 ipopt, 1 nlopt L-BFGS, 2 thesis), strategy (0 trust region, 1 direct),
// primed (0: from rest, the equilibrium at the calibrated lengths inside the timing; 1: solved
// before the clock starts), low_rank (1: the Newton solver factorises K without the tendons'
// rank-one terms, the default; 0: the full Hessian, NewtonOptions::low_rank_tendons).
// BM_ApproachAndGraspIkDesign2Rom: the same on a reduced model (SOFTDRONE_BENCH_ROM).
// Run: build/bench/bench_ik --benchmark_repetitions=3 (figures in BENCHMARKS.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/ik/fem_fingertip_model.hpp"
#include "softdrone/ik/kinematic_gripper_model.hpp"
#include "softdrone/ik/rom_fingertip_model.hpp"
#include "softdrone/ik/tendon_ik.hpp"
#include "softdrone/rom/reduced_model_file.hpp"
#include "softdrone/scene/scene_file.hpp"

namespace {

using namespace softdrone;

const Eigen::Vector4d kCalibrated(0.190, 0.190, 0.208, 0.208);  // Sec. 4.2
const Eigen::Vector3d kApproachTarget(0.05, 0.0, -0.15);        // ahead of the palm
const Eigen::Vector3d kGraspTarget(0.0, 0.0, -0.15);            // below the palm

ik::IkProblem problem(const FingerDesign& d, ik::IkObjective c, const Eigen::Vector3d& o) {
  ik::IkProblem p;
  p.objective = c;
  p.target = o;
  p.initial_rest_lengths = kCalibrated;
  p.lower = Eigen::Vector4d::Constant(d.tendons.rest_length_min);
  p.upper = Eigen::Vector4d::Constant(d.tendons.rest_length_max);
  return p;
}

const FingerDesign& design2() {
  static const FingerDesign d = load_finger_design(SOFTDRONE_SOURCE_DIR "/geometry/design2.json");
  return d;
}

FemScene design2_scene(bool low_rank) {
  static const FemScene s = load_fem_scene(SOFTDRONE_SOURCE_DIR "/geometry/design2_scene.json");
  FemScene scene = s;
  scene.solver.low_rank_tendons = low_rank;
  return scene;
}

struct Counts {
  int iterations = 0, solves = 0, failed = 0;
  bool converged = true;  // both usable: converged, or (the grasp) at the solvable edge
  int at_edge = 0;        // IKs that stopped at the solvable edge
};

Counts approach_and_grasp(ik::FingertipModel& model, optim::Method method,
                          ik::IkStrategy strategy) {
  ik::IkOptions options;
  options.method = method;
  options.strategy = strategy;
  const ik::IkResult a = ik::solve_tendon_ik(
      model, problem(design2(), ik::IkObjective::approach_c2, kApproachTarget), options);
  const ik::IkResult g =
      ik::solve_tendon_ik(model, problem(design2(), ik::IkObjective::grasp, kGraspTarget), options);
  return {a.iterations + g.iterations, a.solves + g.solves, a.failed_trials + g.failed_trials,
          a.usable() && g.usable(),
          (a.status == ik::IkStatus::solvable_edge ? 1 : 0) +
              (g.status == ik::IkStatus::solvable_edge ? 1 : 0)};
}

// The counters both FEM-like cases report.
void report(benchmark::State& state, const Counts& counts, int newton_iterations) {
  state.counters["iterations"] = counts.iterations;
  state.counters["equilibrium_solves"] = counts.solves;
  state.counters["failed_solves"] = counts.failed;
  state.counters["at_solvable_edge"] = counts.at_edge;
  state.counters["newton_iterations"] = newton_iterations;
}

void BM_ApproachAndGraspIkDesign2Fem(benchmark::State& state) {
  const optim::Method methods[] = {optim::Method::ipopt, optim::Method::nlopt_lbfgs,
                                   optim::Method::gradient_descent};
  const optim::Method method = methods[state.range(0)];
  const ik::IkStrategy strategy =
      state.range(1) == 0 ? ik::IkStrategy::trust_region : ik::IkStrategy::direct;
  Counts counts;
  int newton = 0;
  double solve_s = 0.0, jacobian_s = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    auto model = std::make_unique<ik::FemFingertipModel>(design2_scene(state.range(3) != 0));
    if (state.range(2) == 1) model->solve(kCalibrated, {});
    const int newton0 = model->newton_iterations();
    const double solve0 = model->solve_seconds(), jacobian0 = model->adjoint_seconds();
    state.ResumeTiming();
    counts = approach_and_grasp(*model, method, strategy);
    newton = model->newton_iterations() - newton0;
    solve_s = model->solve_seconds() - solve0;
    jacobian_s = model->adjoint_seconds() - jacobian0;
    if (!counts.converged) state.SkipWithError("IK failed");
  }
  report(state, counts, newton);
  state.counters["solve_s"] = solve_s;
  state.counters["jacobian_s"] = jacobian_s;
}
BENCHMARK(BM_ApproachAndGraspIkDesign2Fem)
    ->ArgNames({"method", "direct", "primed", "low_rank"})
    ->ArgsProduct({{0, 1, 2}, {0, 1}, {0, 1}, {1, 0}})
    ->MeasureProcessCPUTime()  // the bodies run on worker threads
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The same IKs on a reduced model of the gripper's finger (SOFTDRONE_BENCH_ROM: a ROM file of
// geometry/design2_scene.json, softdrone rom train), primed at the calibrated lengths; the
// full model's certificate of the final answer is timed separately (certificate_s).
void BM_ApproachAndGraspIkDesign2Rom(benchmark::State& state) {
  const char* path = std::getenv("SOFTDRONE_BENCH_ROM");
  if (!path) {
    state.SkipWithError("set SOFTDRONE_BENCH_ROM to a ROM file of the shipped gripper");
    return;
  }
  const ReducedModel rom = read_reduced_model(path);
  Counts counts;
  double certificate_s = 0.0, residual = 0.0;
  int newton = 0;
  for (auto _ : state) {
    state.PauseTiming();
    ik::RomFingertipModel model(design2_scene(true), rom);
    model.solve(kCalibrated, {});
    state.ResumeTiming();
    counts = approach_and_grasp(model, optim::Method::ipopt, ik::IkStrategy::trust_region);
    state.PauseTiming();
    const auto start = std::chrono::steady_clock::now();
    for (const RomCertificate& c : model.certificates()) residual = std::max(residual, c.residual);
    certificate_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    newton = model.newton_iterations();
    state.ResumeTiming();
    if (!counts.converged) state.SkipWithError("IK failed");
  }
  report(state, counts, newton);
  state.counters["certificate_s"] = certificate_s;
  state.counters["certificate_residual"] = residual;
}
BENCHMARK(BM_ApproachAndGraspIkDesign2Rom)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_ApproachAndGraspIkKinematic(benchmark::State& state) {
  ik::KinematicGripperModel model(design2(), ik::TendonCoupling::thesis_default(4));
  Counts counts;
  for (auto _ : state) {
    counts = approach_and_grasp(model, optim::Method::ipopt, ik::IkStrategy::trust_region);
  }
  state.counters["iterations"] = counts.iterations;
  state.counters["equilibrium_solves"] = counts.solves;
}
BENCHMARK(BM_ApproachAndGraspIkKinematic)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
