#include "runtime_switch.hpp"

#include <cstdlib>
#include <cstring>

namespace softdrone::runtime {

bool tuning_enabled() {
  static const bool enabled = [] {
    const char* plain = std::getenv("SOFTDRONE_PLAIN_RUNTIME");
    return plain == nullptr || std::strcmp(plain, "0") == 0;
  }();
  return enabled;
}

}  // namespace softdrone::runtime
