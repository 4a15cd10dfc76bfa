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
//
// Blas::threaded (a single large factorisation, NewtonOptions::threaded_factorization): only
// the regions opened from CHOLMOD's own code (found by the return address of GOMP_parallel in
// libcholmod's executable segments) run on the calling thread; every other region, i.e.
// OpenBLAS's, forwards to libgomp, and nthreads-var is left alone, so that the dense supernodal
// kernels use omp_get_max_threads() threads. Its results depend on that thread count (OpenBLAS
// splits dpotrf/dsyrk/dgemm/dtrsm differently). Nested in a serial scope it stays serial; where
// libcholmod cannot be located it is a serial scope.
namespace softdrone {

class SerialOpenMpScope {
 public:
  enum class Blas { serial, threaded };
  explicit SerialOpenMpScope(Blas blas = Blas::serial);
  ~SerialOpenMpScope();
  SerialOpenMpScope(const SerialOpenMpScope&) = delete;
  SerialOpenMpScope& operator=(const SerialOpenMpScope&) = delete;

  // True while a scope is open on the calling thread.
  static bool active();
  // True while the innermost scope on the calling thread lets OpenBLAS's regions through.
  static bool blas_threaded();
  // True if ADDRESS lies in the code of the loaded object that defines cholmod_factorize: the
  // test a threaded scope applies to the return address of every region it sees.
  static bool is_cholmod_code(const void* address);

 private:
  bool m_saved_active;
  bool m_saved_threaded;
  int m_saved_threads;
};

}  // namespace softdrone
