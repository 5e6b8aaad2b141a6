// Heap-allocation counter for the "allocates nothing after the first call" tests.
//
// Interposes glibc's malloc for the whole test binary: Eigen's heap matrices call malloc directly
// and operator new ends in malloc too, so every heap allocation is counted in `allocations`.
// Include it from exactly ONE translation unit of a test executable (it defines malloc).
#pragma once

#include <atomic>
#include <cstdlib>

namespace {
std::atomic<long> allocations{0};
}  // namespace

extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
