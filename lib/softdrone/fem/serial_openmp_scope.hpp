#pragma once
// Makes every OpenMP region the calling thread opens a team of one, for the scope's lifetime,
// with the standard per-thread controls only: max-active-levels 0 (no region it opens is
// active) and nthreads-var 1 (so that an OpenMP build of OpenBLAS plans its kernels for one
// thread). Both are the calling thread's own ICVs (OpenMP 5.0 data-environment ICVs), restored
// at the end of the scope; no other thread and no global state is touched.
//
// Why: CHOLMOD 3.0 (SuiteSparse 5, Debian 12) opens `#pragma omp parallel for
// num_threads(CHOLMOD_OMP_NUM_THREADS = 4)` around small loops inside every supernode, whatever
// OMP_NUM_THREADS says; the FEM runs its factorisations and solves single-threaded (bitwise
// results for any thread count) and gets its parallelism from whole bodies and the two halves
// of a split factor (SchurSplitSolver) instead.
//
// An inactive region still costs libgomp a team set-up (about a microsecond); a program may
// link the executables' opt-in runtime (tools/runtime) to run such regions on the calling
// thread directly.
namespace softdrone {

class SerialOpenMpScope {
 public:
  SerialOpenMpScope();
  ~SerialOpenMpScope();
  SerialOpenMpScope(const SerialOpenMpScope&) = delete;
  SerialOpenMpScope& operator=(const SerialOpenMpScope&) = delete;

  // Whether code running on the calling thread, here, may start threads of its own: not inside
  // a parallel region or a scope, and with omp_get_max_threads() > 1.
  static bool may_use_threads();

 private:
  int m_saved_levels;
  int m_saved_threads;
};

}  // namespace softdrone
