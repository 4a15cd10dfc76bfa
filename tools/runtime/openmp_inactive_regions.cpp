// libgomp's GOMP_parallel, the entry point of every `#pragma omp parallel` (GCC >= 4.9), in front
// of libgomp's own: a region that OpenMP makes inactive anyway, opened where the innermost
// enclosing team (if any) has one thread, runs on the calling thread directly (OpenMP's
// semantics of a team of one: omp_get_num_threads() is 1, worksharing loops cover all
// iterations, barriers return at once). See README.md.
#include <dlfcn.h>
#include <omp.h>

#include <cstdio>
#include <cstdlib>

#include "runtime_switch.hpp"

namespace {

using GompParallel = void (*)(void (*)(void*), void*, unsigned, unsigned);

GompParallel libgomp_parallel() {
  static const GompParallel real = [] {
    auto* f = reinterpret_cast<GompParallel>(dlsym(RTLD_NEXT, "GOMP_parallel"));
    if (!f) {  // cannot happen with a shared libgomp; never run regions silently serial
      std::fprintf(stderr, "softdrone: libgomp's GOMP_parallel not found (%s)\n", dlerror());
      std::abort();
    }
    return f;
  }();
  return real;
}

}  // namespace

extern "C" void GOMP_parallel(void (*fn)(void*), void* data, unsigned num_threads, unsigned flags) {
  // Inactive by OpenMP's rules (max-active-levels reached), and an orphaned worksharing loop
  // would bind to a team of one (in a larger team it would share its iterations with threads
  // that never reach it).
  if (omp_get_active_level() >= omp_get_max_active_levels() && omp_get_num_threads() == 1 &&
      softdrone::runtime::tuning_enabled()) {
    fn(data);
    return;
  }
  libgomp_parallel()(fn, data, num_threads, flags);
}
