// The executables' opt-in runtime (tools/runtime), linked into this test as into the CLI: an
// inactive region runs on the calling thread, every other region and thread behaves as usual,
// and SuiteSparse's large blocks come 2 MiB-aligned; with SOFTDRONE_PLAIN_RUNTIME=1 (the
// "plain." tests) neither happens.
#include <SuiteSparse_config.h>
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "softdrone/fem/serial_openmp_scope.hpp"

namespace softdrone {
namespace {

bool plain() {
  const char* v = std::getenv("SOFTDRONE_PLAIN_RUNTIME");
  return v != nullptr && std::strcmp(v, "0") != 0;
}

struct Region {
  int team = 0, level = 0;
  long sum = 0;
};

Region run_region() {
  Region r;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    {
      r.team = omp_get_num_threads();
      r.level = omp_get_level();
    }
    long local = 0;
#pragma omp for schedule(static)
    for (int i = 0; i < 1000; ++i) local += i;
#pragma omp atomic
    r.sum += local;
  }
  return r;
}

TEST(Runtime, AnInactiveRegionRunsOnTheCallingThreadOnlyWhereOpenMpMakesItOne) {
  const Region outside = run_region();  // an active region: libgomp's team
  EXPECT_EQ(outside.team, 2);
  EXPECT_EQ(outside.level, 1);
  EXPECT_EQ(outside.sum, 499500);
  {
    const SerialOpenMpScope serial;
    const Region inside = run_region();
    EXPECT_EQ(inside.team, 1);
    EXPECT_EQ(inside.sum, 499500);
    // Run directly, the region opens no nesting level; through libgomp it opens one.
    EXPECT_EQ(inside.level, plain() ? 1 : 0);
    int other = 0;
    std::thread([&] { other = run_region().team; }).join();
    EXPECT_EQ(other, 2);
  }
  // Nested in an active team of two, an inactive region always goes through libgomp (an
  // orphaned loop would bind to the outer team).
  long sums[2] = {0, 0};
#pragma omp parallel num_threads(2)
  {
    const SerialOpenMpScope serial;
    const Region nested = run_region();
    sums[omp_get_thread_num()] = nested.sum;
  }
  EXPECT_EQ(sums[0], 499500);
  EXPECT_EQ(sums[1], 499500);
}

TEST(Runtime, GompParallelIsInterposedByTheExecutable) {
  Dl_info info{};
  ASSERT_TRUE(dladdr(dlsym(RTLD_DEFAULT, "GOMP_parallel"), &info));
  // Interposed by the executable whatever the switch; the switch decides what it does.
  EXPECT_EQ(std::string(info.dli_fname).find("libgomp"), std::string::npos) << info.dli_fname;
}

TEST(Runtime, SuiteSparsesLargeBlocksAreHugePageAlignedUnlessPlain) {
  EXPECT_EQ(SuiteSparse_config.malloc_func == &std::malloc, plain());
  void* large = SuiteSparse_config.malloc_func(std::size_t{5} << 20);
  void* small = SuiteSparse_config.malloc_func(4096);
  ASSERT_NE(large, nullptr);
  ASSERT_NE(small, nullptr);
  const bool aligned = reinterpret_cast<std::uintptr_t>(large) % (std::size_t{2} << 20) == 0;
  if (!plain()) {
    EXPECT_TRUE(aligned);
  }
  std::memset(large, 1, std::size_t{5} << 20);
  SuiteSparse_config.free_func(large);
  SuiteSparse_config.free_func(small);
}

}  // namespace
}  // namespace softdrone
