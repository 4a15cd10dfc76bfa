// SerialOpenMpScope: regions opened inside a scope run on the calling thread, completely;
// outside a scope, or nested in an enclosing region, OpenMP behaves as usual; a threaded scope
// serialises only CHOLMOD's regions.
#include "fem/serial_openmp_scope.hpp"

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <omp.h>

namespace softdrone {
namespace {

struct RegionReport {
  int team_size = 0;
  long loop_sum = 0;  // of 0 .. 999 over the worksharing loop, across the team
};

RegionReport run_region() {
  RegionReport r;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    r.team_size = omp_get_num_threads();
    long local = 0;
#pragma omp for schedule(static)
    for (int i = 0; i < 1000; ++i) local += i;
#pragma omp atomic
    r.loop_sum += local;
  }
  return r;
}

TEST(SerialOpenMpScope, RunsRegionsOnTheCallingThreadAndRestoresTheThreadCount) {
  const int threads = omp_get_max_threads();
  EXPECT_EQ(run_region().team_size, 2);
  EXPECT_FALSE(SerialOpenMpScope::active());
  {
    const SerialOpenMpScope serial;
    EXPECT_TRUE(SerialOpenMpScope::active());
    EXPECT_EQ(omp_get_max_threads(), 1);
    const RegionReport r = run_region();
    EXPECT_EQ(r.team_size, 1);
    EXPECT_EQ(r.loop_sum, 499500);
    {
      const SerialOpenMpScope nested;  // nesting is harmless
      EXPECT_EQ(run_region().loop_sum, 499500);
    }
    EXPECT_TRUE(SerialOpenMpScope::active());
  }
  EXPECT_FALSE(SerialOpenMpScope::active());
  EXPECT_EQ(omp_get_max_threads(), threads);
  EXPECT_EQ(run_region().team_size, 2);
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

TEST(SerialOpenMpScope, InsideATeamOfOneRegionsRunOnTheCallingThread) {
  RegionReport r;
#pragma omp parallel num_threads(1)
  {
    const SerialOpenMpScope serial;
    r = run_region();
  }
  EXPECT_EQ(r.team_size, 1);
  EXPECT_EQ(r.loop_sum, 499500);
}

TEST(SerialOpenMpScope, AThreadedScopeSerialisesOnlyCholmodsRegions) {
  const int threads = omp_get_max_threads();
  {
    const SerialOpenMpScope threaded(SerialOpenMpScope::Blas::threaded);
    EXPECT_TRUE(SerialOpenMpScope::active());
    EXPECT_TRUE(SerialOpenMpScope::blas_threaded());
    EXPECT_EQ(omp_get_max_threads(), threads);  // OpenBLAS plans for every thread
    EXPECT_EQ(run_region().team_size, 2);       // not opened from CHOLMOD: a real team
    {
      const SerialOpenMpScope serial;  // a serial scope inside is serial
      EXPECT_FALSE(SerialOpenMpScope::blas_threaded());
      EXPECT_EQ(omp_get_max_threads(), 1);
      EXPECT_EQ(run_region().team_size, 1);
    }
    EXPECT_TRUE(SerialOpenMpScope::blas_threaded());
    EXPECT_EQ(omp_get_max_threads(), threads);
  }
  EXPECT_FALSE(SerialOpenMpScope::active());
  {
    const SerialOpenMpScope serial;
    const SerialOpenMpScope threaded(SerialOpenMpScope::Blas::threaded);  // stays serial
    EXPECT_FALSE(SerialOpenMpScope::blas_threaded());
    EXPECT_EQ(omp_get_max_threads(), 1);
    EXPECT_EQ(run_region().team_size, 1);
  }
  EXPECT_EQ(omp_get_max_threads(), threads);
}

TEST(SerialOpenMpScope, TellsCholmodsCodeFromOpenBlasAndOurs) {
  EXPECT_TRUE(SerialOpenMpScope::is_cholmod_code(dlsym(RTLD_DEFAULT, "cholmod_factorize")));
  EXPECT_TRUE(SerialOpenMpScope::is_cholmod_code(dlsym(RTLD_DEFAULT, "cholmod_super_numeric")));
  EXPECT_FALSE(SerialOpenMpScope::is_cholmod_code(dlsym(RTLD_DEFAULT, "dgemm_")));
  EXPECT_FALSE(SerialOpenMpScope::is_cholmod_code(reinterpret_cast<const void*>(&run_region)));
}

}  // namespace
}  // namespace softdrone
