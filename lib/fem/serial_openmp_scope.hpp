#pragma once
// Runs the OpenMP parallel regions that third-party libraries open, on the calling thread.
//
// Why: CHOLMOD 3.0 (SuiteSparse 5, Debian 12) opens `#pragma omp parallel for
// num_threads(CHOLMOD_OMP_NUM_THREADS = 4)` around small loops inside every supernode, whatever
// OMP_NUM_THREADS says. Each region costs a team start and a futex wake-up (about 7 us on this
// VM) even when it is serialised, which is more than the arithmetic: the 1230-node box's
// factorisation takes 11 ms with those regions and 4 ms without (bench/bench_fem_kernels.cpp).
//
// How: this module defines GOMP_parallel, the libgomp entry point of every `omp parallel`, in
// front of libgomp's. Inside a scope, on a thread that is in no parallel region or in a team of
// one (a study's `num_threads(1)` region), a region's body runs directly on the calling thread
// as an orphaned region (OpenMP semantics for a team of one: omp_get_num_threads() is 1,
// worksharing loops cover all iterations, barriers return at once). Everywhere else (outside a
// scope, or inside a team of several threads, where an orphaned loop would bind to that team)
// it forwards to libgomp unchanged. The scope also sets the
// calling thread's nthreads-var to 1, so that an OpenMP build of OpenBLAS plans its split for one
// thread (it would otherwise wait for partner threads that never come).
namespace softdrone {

class SerialOpenMpScope {
 public:
  SerialOpenMpScope();
  ~SerialOpenMpScope();
  SerialOpenMpScope(const SerialOpenMpScope&) = delete;
  SerialOpenMpScope& operator=(const SerialOpenMpScope&) = delete;

  // True while a scope is open on the calling thread.
  static bool active();

 private:
  bool m_outer;  // the outermost scope on this thread restores the state
  int m_saved_threads;
};

}  // namespace softdrone
