// The winch-travel robustness benchmark (docs/fem.md "Continuation and the time limit"): the
// shipped gripper (geometry/design2_scene.json, the default resolution) solved at points of the
// box of its four rest lengths, each within the design's winch travel [rest_length_min,
// rest_length_max]: N points of the 4-D Sobol sequence and, with C = 1, the 16 corners. With
// S = 0 each is solved from rest by a fresh solver; with S = 1 from the calibrated equilibrium
// {190, 190, 208, 208} mm (a fresh solver that has just solved it, warm-started from it).
//   BM_WinchTravel/N/S/C: one pass over the points (Iterations(1); it takes hours for N = 64).
// Counters: points, converged (fraction), median_s / max_s (wall per solve), median_iterations /
// max_iterations (Newton iterations per solve). Each point's line goes to stderr as it ends.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <vector>

#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "softdrone/study/sampling.hpp"

namespace softdrone {
namespace {

// The Sobol points (digitally shifted, seed 1) and, with CORNERS, the box's 16 corners.
std::vector<Eigen::VectorXd> winch_travel_points(double low, double high, int sobol, bool corners) {
  std::vector<Eigen::VectorXd> points;
  for (const std::vector<double>& u : sobol_points(sobol, 4, 1)) {
    Eigen::VectorXd l(4);
    for (int g = 0; g < 4; ++g) l[g] = low + u[static_cast<std::size_t>(g)] * (high - low);
    points.push_back(l);
  }
  for (int c = 0; corners && c < 16; ++c) {
    Eigen::VectorXd l(4);
    for (int g = 0; g < 4; ++g) l[g] = (c >> g) & 1 ? high : low;
    points.push_back(l);
  }
  return points;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void BM_WinchTravel(benchmark::State& state) {
  const int sobol = static_cast<int>(state.range(0));
  const bool from_calibrated = state.range(1) != 0, corners = state.range(2) != 0;
  const FemScene scene = load_fem_scene(SOFTDRONE_SOURCE_DIR "/geometry/design2_scene.json");
  const FingerDesign design = load_finger_design(SOFTDRONE_SOURCE_DIR "/geometry/design2.json");
  const std::vector<Eigen::VectorXd> points = winch_travel_points(
      design.tendons.rest_length_min, design.tendons.rest_length_max, sobol, corners);
  Eigen::VectorXd calibrated(4);
  calibrated << 0.190, 0.190, 0.208, 0.208;
  std::vector<double> seconds, iterations;
  int converged = 0;
  for (auto _ : state) {
    for (const Eigen::VectorXd& l : points) {
      state.PauseTiming();
      EquilibriumSolver solver(scene);
      Eigen::MatrixXd start;
      if (from_calibrated) {
        if (!solver.solve(calibrated).converged()) state.SkipWithError("calibrated state");
        start = solver.positions();
      }
      state.ResumeTiming();
      const auto t0 = std::chrono::steady_clock::now();
      const SolveSummary s =
          solver.solve(l, Eigen::Isometry3d::Identity(), from_calibrated ? &start : nullptr);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      seconds.push_back(wall);
      iterations.push_back(s.iterations);
      converged += s.converged() ? 1 : 0;
      std::cerr << "winch travel " << (1e3 * l).transpose() << " mm: " << s.report() << "\n";
    }
  }
  state.counters["points"] = static_cast<double>(points.size());
  state.counters["converged"] = converged / static_cast<double>(points.size());
  state.counters["median_s"] = median(seconds);
  state.counters["max_s"] = *std::max_element(seconds.begin(), seconds.end());
  state.counters["median_iterations"] = median(iterations);
  state.counters["max_iterations"] = *std::max_element(iterations.begin(), iterations.end());
}
BENCHMARK(BM_WinchTravel)
    ->Args({64, 0, 1})
    ->Args({64, 1, 1})
    ->Args({2, 0, 0})  // a short check of the program: two Sobol points from rest
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace
}  // namespace softdrone

BENCHMARK_MAIN();
