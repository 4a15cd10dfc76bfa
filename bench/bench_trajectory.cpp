// Minimum-snap solve times (thesis Sec. 4.1.1: ~0.02 s per solve in Python/cvxopt).
// Targets: 2 segments <= 20 us, 10 segments <= 200 us.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>

#include "softdrone/trajectory/min_snap.hpp"

namespace {

softdrone::MinSnapProblem problem(int segments) {
  softdrone::MinSnapProblem p;
  for (int i = 0; i <= segments; ++i) {
    softdrone::Waypoint w;
    w.t = 1.0 * i;
    w.fixed.assign(4, {});
    w.fixed[0] = {std::cos(0.7 * i), std::sin(0.7 * i), 1.0 + 0.1 * i, std::nullopt};
    if (i == 0 || i == segments) {
      for (std::size_t d = 1; d < 4; ++d) w.fixed[d] = {0.0, 0.0, 0.0, 0.0};
      w.fixed[0][3] = 0.0;
    }
    if (i == segments / 2 && i > 0 && i < segments) w.fixed[1] = {0.5, 0.0, -0.125, std::nullopt};
    p.waypoints.push_back(w);
  }
  return p;
}

void BM_MinSnap(benchmark::State& state) {
  Eigen::setNbThreads(1);
  const softdrone::MinSnapProblem p = problem(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    softdrone::MinSnapResult r = softdrone::solve_min_snap(p);
    benchmark::DoNotOptimize(r.snap_cost);
  }
}
BENCHMARK(BM_MinSnap)->Arg(2)->Arg(10)->Unit(benchmark::kMicrosecond);

void BM_MinSnapKkt(benchmark::State& state) {
  Eigen::setNbThreads(1);
  const softdrone::MinSnapProblem p = problem(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    softdrone::MinSnapResult r = softdrone::solve_min_snap(p, softdrone::MinSnapMethod::kkt);
    benchmark::DoNotOptimize(r.snap_cost);
  }
}
BENCHMARK(BM_MinSnapKkt)->Arg(2)->Arg(10)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
