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
#include "support/openmp_region.hpp"

namespace softdrone {
namespace {

bool plain() {
  const char* v = std::getenv("SOFTDRONE_PLAIN_RUNTIME");
  return v != nullptr && std::strcmp(v, "0") != 0;
}

using test::run_region;

TEST(Runtime, AnInactiveRegionRunsOnTheCallingThreadOnlyWhereOpenMpMakesItOne) {
  const test::RegionReport outside = run_region();  // an active region: libgomp's team
  EXPECT_EQ(outside.team_size, 2);
  EXPECT_EQ(outside.level, 1);
  EXPECT_EQ(outside.loop_sum, 499500);
  {
    const SerialOpenMpScope serial;
    const test::RegionReport inside = run_region();
    EXPECT_EQ(inside.team_size, 1);
    EXPECT_EQ(inside.loop_sum, 499500);
    // Run directly, the region opens no nesting level; through libgomp it opens one.
    EXPECT_EQ(inside.level, plain() ? 1 : 0);
    int other = 0;
    std::thread([&] { other = run_region().team_size; }).join();
    EXPECT_EQ(other, 2);
  }
  // Nested in an active team of two, an inactive region always goes through libgomp (an
  // orphaned loop would bind to the outer team).
  long sums[2] = {0, 0};
#pragma omp parallel num_threads(2)
  {
    const SerialOpenMpScope serial;
    const test::RegionReport nested = run_region();
    sums[omp_get_thread_num()] = nested.loop_sum;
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
