#pragma once
// Whether the executables' runtime tuning is on: unless SOFTDRONE_PLAIN_RUNTIME is set to a
// value other than "0" (read once).
namespace softdrone::runtime {

bool tuning_enabled();

}  // namespace softdrone::runtime
