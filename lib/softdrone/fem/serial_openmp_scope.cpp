#include "softdrone/fem/serial_openmp_scope.hpp"

#include <omp.h>

namespace softdrone {

SerialOpenMpScope::SerialOpenMpScope()
    : m_saved_levels(omp_get_max_active_levels()), m_saved_threads(omp_get_max_threads()) {
  omp_set_max_active_levels(0);
  omp_set_num_threads(1);
}

SerialOpenMpScope::~SerialOpenMpScope() {
  omp_set_num_threads(m_saved_threads);
  omp_set_max_active_levels(m_saved_levels);
}

bool SerialOpenMpScope::may_use_threads() {
  return omp_get_level() == 0 && omp_get_max_active_levels() > 0 && omp_get_max_threads() > 1;
}

}  // namespace softdrone
