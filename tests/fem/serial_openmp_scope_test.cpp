// SerialOpenMpScope: regions opened inside a scope are teams of one that cover their whole loop,
// by the standard per-thread controls only; outside a scope, on other threads and after it,
// OpenMP behaves as usual. And the library leaves the process as it found it: libgomp's own
// GOMP_parallel, SuiteSparse's own allocator, every thread's OpenMP controls restored.
#include "softdrone/fem/serial_openmp_scope.hpp"

#include <SuiteSparse_config.h>
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdlib>
#include <string>
#include <thread>

#include "fem_test_util.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"
#include "support/openmp_region.hpp"

namespace softdrone {
namespace {

using test::run_region;

TEST(SerialOpenMpScope, MakesRegionsTeamsOfOneAndRestoresTheControls) {
  const int threads = omp_get_max_threads(), levels = omp_get_max_active_levels();
  EXPECT_EQ(run_region().team_size, 2);
  EXPECT_EQ(SerialOpenMpScope::may_use_threads(), threads > 1);
  {
    const SerialOpenMpScope serial;
    EXPECT_FALSE(SerialOpenMpScope::may_use_threads());
    EXPECT_EQ(omp_get_max_threads(), 1);
    const test::RegionReport r = run_region();
    EXPECT_EQ(r.team_size, 1);
    EXPECT_EQ(r.loop_sum, 499500);
    {
      const SerialOpenMpScope nested;  // nesting is harmless
      EXPECT_EQ(run_region().loop_sum, 499500);
    }
    EXPECT_EQ(omp_get_max_threads(), 1);
  }
  EXPECT_EQ(omp_get_max_threads(), threads);
  EXPECT_EQ(omp_get_max_active_levels(), levels);
  EXPECT_EQ(run_region().team_size, 2);
}

TEST(SerialOpenMpScope, LeavesOtherThreadsAlone) {
  const SerialOpenMpScope serial;
  int other_team = 0;
  std::thread([&] { other_team = run_region().team_size; }).join();
  EXPECT_EQ(other_team, 2);
  EXPECT_EQ(run_region().team_size, 1);
}

TEST(SerialOpenMpScope, InsideAnEnclosingRegionEveryThreadStillCoversItsWholeLoop) {
  long sums[2] = {0, 0};
#pragma omp parallel num_threads(2)
  {
    const SerialOpenMpScope serial;  // must not bind an orphaned loop to the outer team
    sums[omp_get_thread_num()] = run_region().loop_sum;
  }
  EXPECT_EQ(sums[0], 499500);
  EXPECT_EQ(sums[1], 499500);
}

// The loaded object that defines SYMBOL's address, as the dynamic linker resolves it here.
std::string object_defining(const char* symbol) {
  Dl_info info{};
  void* address = dlsym(RTLD_DEFAULT, symbol);
  if (!address || !dladdr(address, &info) || !info.dli_fname) return {};
  return info.dli_fname;
}

TEST(LibraryProcessState, AProgramLinkingTheLibrarySeesOpenMpAndSuiteSparseAsUsual) {
  const int threads = omp_get_max_threads(), levels = omp_get_max_active_levels();
  // Solves on worker threads (two bodies), and a single body whose factor is split.
  FemScene scene = test::box_scene({0.04, 0.03, 0.03}, {8, 6, 6});
  scene.bodies.push_back(scene.bodies[0]);
  EquilibriumSolver two(scene);
  ASSERT_TRUE(two.solve(Eigen::VectorXd()).converged());
  scene.bodies.resize(1);
  scene.solver.split_factorization_min_flops = 0.0;
  EquilibriumSolver split(scene);
  ASSERT_TRUE(split.solve(Eigen::VectorXd()).converged());
  // libgomp's own entry point, SuiteSparse's own allocator, this thread's controls unchanged.
  EXPECT_NE(object_defining("GOMP_parallel").find("libgomp"), std::string::npos)
      << object_defining("GOMP_parallel");
  EXPECT_TRUE(SuiteSparse_config.malloc_func == &std::malloc);
  EXPECT_TRUE(SuiteSparse_config.free_func == &std::free);
  EXPECT_EQ(omp_get_max_threads(), threads);
  EXPECT_EQ(omp_get_max_active_levels(), levels);
  const test::RegionReport r = run_region();
  EXPECT_EQ(r.team_size, 2);
  EXPECT_EQ(r.loop_sum, 499500);
}

}  // namespace
}  // namespace softdrone
