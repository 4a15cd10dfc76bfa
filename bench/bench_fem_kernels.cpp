// GCC 12 false -Wnull-dereference inside Eigen's CHOLMOD wrapper, as in lib/fem/newton_solver.cpp.
#pragma GCC diagnostic ignored "-Wnull-dereference"
// The pieces of one Newton iteration on the 1230-node box of bench_fem (docs/fem.md): element
// assembly of energy / gradient / Hessian, and the sparse Cholesky factorisation with each
// candidate back end. Used to choose the solver's defaults; figures in BENCHMARKS.md.
#include <benchmark/benchmark.h>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <optional>

#include "fem/fem_model.hpp"
#include "fem/serial_openmp_scope.hpp"
#include "mesh/structured_box_mesh.hpp"

namespace softdrone {
namespace {

struct BoxFixture {
  std::unique_ptr<FemModel> model;
  Eigen::VectorXd y;
  Eigen::SparseMatrix<double> h;
  explicit BoxFixture(int scale) {
    FemBody body;
    body.mesh = structured_box_mesh({0.2, 0.02, 0.025}, {40 * scale, 4 * scale, 5 * scale});
    for (int i = 0; i < body.mesh.nodes.rows(); ++i)
      if (body.mesh.nodes(i, 0) == 0.0) body.pins.push_back(i);
    model = std::make_unique<FemModel>(std::move(body), Material{}, 1e6, 0);
    model->set_base(Eigen::Isometry3d::Identity(), Eigen::Vector3d(0.0, 0.0, -9.81));
    y = model->rest_positions();
    // A deformed configuration with a positive definite Hessian: a 1% stretch along the box
    // (a shear would not do: neo-Hookean element Hessians are indefinite under any shear).
    for (int i = 0; i < model->num_nodes(); ++i) y[3 * i] *= 1.01;
    model->hessian(y, false, h);
  }
};

void BM_Energy(benchmark::State& state) {
  BoxFixture f(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(f.model->energy(f.y));
}
BENCHMARK(BM_Energy)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_Gradient(benchmark::State& state) {
  BoxFixture f(static_cast<int>(state.range(0)));
  Eigen::VectorXd g;
  for (auto _ : state) benchmark::DoNotOptimize(f.model->gradient(f.y, g));
}
BENCHMARK(BM_Gradient)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_Hessian(benchmark::State& state) {
  BoxFixture f(static_cast<int>(state.range(0)));
  Eigen::VectorXd g;
  for (auto _ : state) benchmark::DoNotOptimize(f.model->hessian(f.y, false, f.h, &g));
}
BENCHMARK(BM_Hessian)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// Numeric factorisation of the fixture's Hessian. Second argument: 1 = inside a
// SerialOpenMpScope as the Newton solver runs it (lib/fem), 0 = without, so that CHOLMOD 3 opens
// its 4-thread OpenMP teams in every supernode.
template <typename Solver>
void BM_Factorize(benchmark::State& state) {
  BoxFixture f(static_cast<int>(state.range(0)));
  std::optional<SerialOpenMpScope> serial;
  if (state.range(1) != 0) serial.emplace();
  Solver solver;
  solver.analyzePattern(f.h);
  for (auto _ : state) {
    solver.factorize(f.h);
    if (solver.info() != Eigen::Success) state.SkipWithError("not positive definite");
  }
}
using Lower = Eigen::SparseMatrix<double>;
BENCHMARK(BM_Factorize<Eigen::CholmodSupernodalLLT<Lower, Eigen::Lower>>)
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Factorize<Eigen::CholmodSimplicialLLT<Lower, Eigen::Lower>>)
    ->Args({1, 1})
    ->Args({2, 1})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Factorize<Eigen::CholmodSimplicialLDLT<Lower, Eigen::Lower>>)
    ->Args({1, 1})
    ->Args({2, 1})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Factorize<Eigen::SimplicialLLT<Lower, Eigen::Lower>>)
    ->Args({1, 1})
    ->Args({2, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace softdrone

BENCHMARK_MAIN();
