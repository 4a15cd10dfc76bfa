#include "fem/serial_openmp_scope.hpp"

#include <dlfcn.h>
#include <link.h>
#include <omp.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace softdrone {
namespace {

thread_local bool t_serial = false;
thread_local bool t_blas_threaded = false;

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

// The executable (PF_X) segments of the loaded object that defines cholmod_factorize.
struct CodeRanges {
  static constexpr int capacity = 8;
  std::uintptr_t begin[capacity] = {}, end[capacity] = {};
  int count = 0;
  bool contains(std::uintptr_t a) const {
    for (int k = 0; k < count; ++k)
      if (a >= begin[k] && a < end[k]) return true;
    return false;
  }
};

const CodeRanges& cholmod_code() {
  static const CodeRanges ranges = [] {
    struct Search {
      std::uintptr_t probe;
      CodeRanges found;
    } search{reinterpret_cast<std::uintptr_t>(dlsym(RTLD_DEFAULT, "cholmod_factorize")), {}};
    if (search.probe == 0) return search.found;
    dl_iterate_phdr(
        [](dl_phdr_info* info, std::size_t, void* data) {
          auto& s = *static_cast<Search*>(data);
          CodeRanges r;
          for (int k = 0; k < info->dlpi_phnum && r.count < CodeRanges::capacity; ++k) {
            const ElfW(Phdr)& p = info->dlpi_phdr[k];
            if (p.p_type != PT_LOAD || !(p.p_flags & PF_X)) continue;
            r.begin[r.count] = info->dlpi_addr + p.p_vaddr;
            r.end[r.count] = r.begin[r.count] + p.p_memsz;
            ++r.count;
          }
          if (!r.contains(s.probe)) return 0;
          s.found = r;
          return 1;
        },
        &search);
    return search.found;
  }();
  return ranges;
}

}  // namespace

SerialOpenMpScope::SerialOpenMpScope(Blas blas)
    : m_saved_active(t_serial),
      m_saved_threaded(t_blas_threaded),
      m_saved_threads(omp_get_max_threads()) {
  // Threaded only at the outermost scope or inside another threaded one, and only where
  // CHOLMOD's regions can be told apart.
  const bool threaded =
      blas == Blas::threaded && (!t_serial || t_blas_threaded) && cholmod_code().count > 0;
  t_serial = true;
  t_blas_threaded = threaded;
  if (!threaded) omp_set_num_threads(1);
}

SerialOpenMpScope::~SerialOpenMpScope() {
  t_serial = m_saved_active;
  t_blas_threaded = m_saved_threaded;
  omp_set_num_threads(m_saved_threads);
}

bool SerialOpenMpScope::active() {
  return t_serial;
}

bool SerialOpenMpScope::blas_threaded() {
  return t_serial && t_blas_threaded;
}

bool SerialOpenMpScope::is_cholmod_code(const void* address) {
  return cholmod_code().contains(reinterpret_cast<std::uintptr_t>(address));
}

}  // namespace softdrone

// The libgomp ABI entry point of `#pragma omp parallel` (GCC >= 4.9). See the header.
extern "C" void GOMP_parallel(void (*fn)(void*), void* data, unsigned num_threads, unsigned flags) {
  // Only where the innermost enclosing team (if any) has one thread: an orphaned worksharing
  // loop binds to that team, and in a larger one it would share its iterations with threads
  // that never reach it.
  if (softdrone::t_serial && omp_get_num_threads() == 1 &&
      (!softdrone::t_blas_threaded ||
       softdrone::cholmod_code().contains(
           reinterpret_cast<std::uintptr_t>(__builtin_return_address(0))))) {
    fn(data);
    return;
  }
  softdrone::libgomp_parallel()(fn, data, num_threads, flags);
}
