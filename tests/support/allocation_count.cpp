// SPDX-License-Identifier: MIT
#include "tests/support/allocation_count.h"

#include <atomic>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)  // g++
#define XANIM_COUNT_WITH_ASAN_HOOK 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)  // clang++
#define XANIM_COUNT_WITH_ASAN_HOOK 1
#endif
#endif

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#ifdef XANIM_COUNT_WITH_ASAN_HOOK

// GCC ships no <sanitizer/allocator_interface.h>; the declaration is compiler-rt's, and both
// compilers' runtimes export the function.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {

void count_allocation(const volatile void*, std::size_t) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}
void ignore_free(const volatile void*) {}

// Installed during static initialisation, before main starts any thread (the runtime requires
// it); the binary links this file whole (an object library), so this always runs.
const int g_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(count_allocation, ignore_free);

}  // namespace

#else

// The replaceable forms every other form falls back on: new[] and nothrow new call operator
// new, delete[] and the sized deletes call operator delete (C++20 [new.delete]).
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

#endif

namespace xanim::test_support {

long allocations() {
#ifdef XANIM_COUNT_WITH_ASAN_HOOK
  // A count that never moves would pass every "allocates nothing" test.
  if (g_hooks_installed == 0) {
    std::fputs("allocation_count: AddressSanitizer refused the allocation hook\n", stderr);
    std::abort();
  }
#endif
  return g_allocations.load(std::memory_order_relaxed);
}

}  // namespace xanim::test_support
