#include "fem/serial_openmp_scope.hpp"

#include <dlfcn.h>
#include <omp.h>

#include <cstdio>
#include <cstdlib>

namespace softdrone {
namespace {

thread_local bool t_serial = false;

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

SerialOpenMpScope::SerialOpenMpScope() : m_outer(!t_serial), m_saved_threads(0) {
  if (!m_outer) return;
  m_saved_threads = omp_get_max_threads();
  omp_set_num_threads(1);
  t_serial = true;
}

SerialOpenMpScope::~SerialOpenMpScope() {
  if (!m_outer) return;
  t_serial = false;
  omp_set_num_threads(m_saved_threads);
}

bool SerialOpenMpScope::active() {
  return t_serial;
}

}  // namespace softdrone

// The libgomp ABI entry point of `#pragma omp parallel` (GCC >= 4.9). See the header.
extern "C" void GOMP_parallel(void (*fn)(void*), void* data, unsigned num_threads, unsigned flags) {
  // Only where the innermost enclosing team (if any) has one thread: an orphaned worksharing
  // loop binds to that team, and in a larger one it would share its iterations with threads
  // that never reach it.
  if (softdrone::t_serial && omp_get_num_threads() == 1) {
    fn(data);
    return;
  }
  softdrone::libgomp_parallel()(fn, data, num_threads, flags);
}
