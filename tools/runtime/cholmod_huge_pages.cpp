// SuiteSparse's large blocks (a factor's values, the supernodal update workspace) on transparent
// huge pages. A 24k-dof factor is 54 MB: on 4 KiB pages its first touch costs ~13k page faults
// (most of a factorisation's time on a virtual machine) and every triangular solve walks ~13k
// TLB entries; on 2 MiB pages both are ~27. Installed before main() (see README.md).
#include <SuiteSparse_config.h>
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "runtime_switch.hpp"

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;

// Blocks of at least 2 MiB: 2 MiB-aligned, advised MADV_HUGEPAGE (honoured where THP is
// "always" or "madvise", ignored where it is "never"); smaller ones from malloc. Every block is
// freed by free(), so blocks allocated before or after the switch mix safely.
void* allocate(std::size_t bytes) {
  if (bytes < kHugePage) return std::malloc(bytes);
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* block = nullptr;
  if (posix_memalign(&block, kHugePage, rounded) != 0) return nullptr;
  madvise(block, rounded, MADV_HUGEPAGE);  // advice only: a failure leaves 4 KiB pages
  return block;
}

void* allocate_zeroed(std::size_t count, std::size_t size) {
  if (size != 0 && count > SIZE_MAX / size) return nullptr;
  const std::size_t bytes = count * size;
  if (bytes < kHugePage) return std::calloc(count, size);
  void* block = allocate(bytes);
  if (block) std::memset(block, 0, bytes);
  return block;
}

[[maybe_unused]] const bool installed = [] {
  if (!softdrone::runtime::tuning_enabled()) return false;
  SuiteSparse_config.malloc_func = allocate;
  SuiteSparse_config.calloc_func = allocate_zeroed;
  SuiteSparse_config.realloc_func = std::realloc;  // glibc reallocates aligned blocks too
  SuiteSparse_config.free_func = std::free;
  return true;
}();

}  // namespace
