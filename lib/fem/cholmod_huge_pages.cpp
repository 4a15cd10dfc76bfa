#include "fem/cholmod_huge_pages.hpp"

#include <SuiteSparse_config.h>
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace softdrone {
namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;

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

}  // namespace

void use_huge_pages_for_cholmod() {
  static std::once_flag once;
  std::call_once(once, [] {
    SuiteSparse_config.malloc_func = allocate;
    SuiteSparse_config.calloc_func = allocate_zeroed;
    SuiteSparse_config.realloc_func = std::realloc;  // glibc reallocates aligned blocks too
    SuiteSparse_config.free_func = std::free;
  });
}

}  // namespace softdrone
