#pragma once
// One OpenMP region of two threads with a worksharing loop, for the tests of how regions run
// (tests/fem's SerialOpenMpScope, tests/runtime's executables' runtime).
#include <omp.h>

namespace softdrone::test {

struct RegionReport {
  int team_size = 0;  // omp_get_num_threads() inside
  int level = 0;      // omp_get_level() inside: 0 when the region ran directly on the caller
  long loop_sum = 0;  // of 0 .. 999 over the worksharing loop, across the team
};

inline RegionReport run_region() {
  RegionReport r;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    {
      r.team_size = omp_get_num_threads();
      r.level = omp_get_level();
    }
    long local = 0;
#pragma omp for schedule(static)
    for (int i = 0; i < 1000; ++i) local += i;
#pragma omp atomic
    r.loop_sum += local;
  }
  return r;
}

}  // namespace softdrone::test
