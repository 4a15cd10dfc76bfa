// GCC 12 false -Wnull-dereference inside Eigen's CHOLMOD wrapper, as in
// lib/softdrone/fem/newton_solver.cpp.
#pragma GCC diagnostic ignored "-Wnull-dereference"
// The pieces of one Newton iteration on the 1230-node box of bench_fem (docs/fem.md): element
// assembly of energy / gradient / Hessian, and the sparse Cholesky factorisation with each
// candidate back end. Used to choose the solver's defaults; figures in BENCHMARKS.md.
#include <benchmark/benchmark.h>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <utility>

#include "softdrone/fem/fem_model.hpp"
#include "softdrone/fem/serial_openmp_scope.hpp"
#include "softdrone/mesh/structured_box_mesh.hpp"
#include "softdrone/scene/scene_file.hpp"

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
// SerialOpenMpScope as the Newton solver runs it (lib/softdrone/fem), 0 = without, so that CHOLMOD
// 3 opens its 4-thread OpenMP teams in every supernode. (SOFTDRONE_PLAIN_RUNTIME=1 times the serial
// scope's inactive regions through libgomp instead of on the calling thread, tools/runtime.)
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

// One Design 2 finger of geometry/design2_scene.json (2636 nodes) at rest (its Hessian is
// positive definite there: elastic PSD plus the pins).
struct FingerFixture {
  std::unique_ptr<FemModel> model;
  Eigen::VectorXd y;
  Eigen::SparseMatrix<double> h;
  // WITH_TENDONS = false drops the finger's tendons (to see what their dense blocks cost);
  // LOW_RANK: h is K of the split H = K + U D U^T (FemModel::low_rank_pattern, no dense blocks).
  explicit FingerFixture(bool with_tendons = true, bool low_rank = false) {
    FemScene scene =
        load_fem_scene(std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry/design2_scene.json");
    if (!with_tendons) scene.bodies.front().tendons.clear();
    model = std::make_unique<FemModel>(std::move(scene.bodies.front()), scene.material,
                                       scene.pin_stiffness, scene.num_groups);
    y = model->rest_positions();
    if (low_rank) {
      LowRankHessian split;
      model->hessian(y, false, split);
      h = split.k;
    } else {
      model->hessian(y, false, h);
    }
  }
};

// The Hessian a factorisation benchmark runs on, chosen by its first argument: box scale 1 or
// 2, 0 for the Design 2 finger, -1 for the finger without its tendons, -2 for its K (the Hessian
// without the tendons' rank-one terms, what the Newton solver factorises).
struct BenchmarkHessian {
  std::optional<BoxFixture> box;
  std::optional<FingerFixture> finger;
  Eigen::SparseMatrix<double>* h = nullptr;
  explicit BenchmarkHessian(std::int64_t which) {
    if (which > 0) {
      box.emplace(static_cast<int>(which));
      h = &box->h;
    } else {
      finger.emplace(which != -1, which == -2);
      h = &finger->h;
    }
  }
};

// Fill-reducing orderings of CHOLMOD's supernodal LL^T. First argument: BenchmarkHessian's;
// second: 0 = CHOLMOD's default
// (AMD, METIS only if AMD's fill is high), 1 = AMD, 2 = METIS, 3 = NESDIS. Counters: flops and
// nnz(L) of the analysis, the analysis time (once per mesh) and the numeric factorisation (timed).
void BM_Ordering(benchmark::State& state) {
  const BenchmarkHessian fixture(state.range(0));
  Eigen::SparseMatrix<double>* h = fixture.h;
  const SerialOpenMpScope serial;
  Eigen::CholmodSupernodalLLT<Lower, Eigen::Lower> solver;
  cholmod_common& c = solver.cholmod();
  const int orderings[] = {0, CHOLMOD_AMD, CHOLMOD_METIS, CHOLMOD_NESDIS};
  if (state.range(1) > 0) {
    c.nmethods = 1;
    c.method[0].ordering = orderings[state.range(1)];
  }
  const auto start = std::chrono::steady_clock::now();
  solver.analyzePattern(*h);
  state.counters["analyse_ms"] =
      1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  state.counters["Mflop"] = c.fl * 1e-6;
  state.counters["lnz"] = c.lnz;
  for (auto _ : state) {
    solver.factorize(*h);
    if (solver.info() != Eigen::Success) state.SkipWithError("not positive definite");
  }
}
BENCHMARK(BM_Ordering)
    ->ArgsProduct({{1, 2, 0, -1, -2}, {0, 1, 2, 3}})
    ->Unit(benchmark::kMillisecond);

// The transposes of cholmod_factorize: given the lower triangle of H and a fill-reducing
// permutation P, CHOLMOD forms triu(P H P^T) and then its transpose before every numeric
// factorisation; given the lower triangle of P H P^T itself and the natural ordering (no
// postorder) it factorises the input as it is. Argument: box scale (0: Design 2 finger);
// second: 0 = H with CHOLMOD's ordering (the solver's way), 1 = P H P^T pre-permuted.
void BM_FactorizePermuted(benchmark::State& state) {
  const BenchmarkHessian fixture(state.range(0));
  Eigen::SparseMatrix<double> h = *fixture.h;
  const SerialOpenMpScope serial;
  cholmod_common c;
  cholmod_start(&c);
  c.supernodal = CHOLMOD_SUPERNODAL;
  c.final_asis = 1;
  cholmod_sparse a = Eigen::viewAsCholmod(std::as_const(h).selfadjointView<Eigen::Lower>());
  cholmod_factor* factor = cholmod_analyze(&a, &c);
  if (state.range(1) != 0) {
    Eigen::VectorXi inverse(h.rows());
    const int* perm = static_cast<const int*>(factor->Perm);
    for (int k = 0; k < h.rows(); ++k) inverse[perm[k]] = k;
    const Eigen::PermutationMatrix<Eigen::Dynamic> p(inverse);
    Eigen::SparseMatrix<double> full;
    full = h.selfadjointView<Eigen::Lower>().twistedBy(p);
    h = full.triangularView<Eigen::Lower>();
    cholmod_free_factor(&factor, &c);
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_NATURAL;
    c.postorder = 0;
    a = Eigen::viewAsCholmod(std::as_const(h).selfadjointView<Eigen::Lower>());
    factor = cholmod_analyze(&a, &c);
  }
  state.counters["Mflop"] = c.fl * 1e-6;
  state.counters["lnz"] = c.lnz;
  for (auto _ : state) {
    cholmod_factorize(&a, factor, &c);
    if (c.status != CHOLMOD_OK) state.SkipWithError("not positive definite");
  }
  cholmod_free_factor(&factor, &c);
  cholmod_finish(&c);
}
BENCHMARK(BM_FactorizePermuted)->ArgsProduct({{1, 2, 0}, {0, 1}})->Unit(benchmark::kMillisecond);

// Supernode amalgamation (CHOLMOD's nrelax / zrelax): bigger supernodes run the dense kernels
// at a higher rate but factorise explicit zeros. Second argument: 0 = defaults (4, 16, 48 /
// 0.8, 0.1, 0.05), 1 = (16, 64, 128 / 0.8, 0.2, 0.1), 2 = (32, 128, 256 / 0.9, 0.3, 0.15).
void BM_Relaxation(benchmark::State& state) {
  const BenchmarkHessian fixture(state.range(0));
  Eigen::SparseMatrix<double>* h = fixture.h;
  const SerialOpenMpScope serial;
  Eigen::CholmodSupernodalLLT<Lower, Eigen::Lower> solver;
  cholmod_common& c = solver.cholmod();
  const std::size_t nrelax[3][3] = {{4, 16, 48}, {16, 64, 128}, {32, 128, 256}};
  const double zrelax[3][3] = {{0.8, 0.1, 0.05}, {0.8, 0.2, 0.1}, {0.9, 0.3, 0.15}};
  for (int k = 0; k < 3; ++k) {
    c.nrelax[k] = nrelax[state.range(1)][k];
    c.zrelax[k] = zrelax[state.range(1)][k];
  }
  solver.analyzePattern(*h);
  for (auto _ : state) {
    solver.factorize(*h);
    if (solver.info() != Eigen::Success) state.SkipWithError("not positive definite");
  }
}
BENCHMARK(BM_Relaxation)->ArgsProduct({{1, 2, 0}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace softdrone

BENCHMARK_MAIN();
