#pragma once
// Counts the heap allocations of a test program, for the checks that a hot loop allocates
// nothing: replaces the global operator new and delete. Include it in exactly one source file
// of a test program (a second would define the operators twice).

#include <atomic>
#include <cstdlib>
#include <new>

namespace mixme::test_support {

// operator new calls so far, in every thread.
inline std::atomic<long> g_allocations{0};

inline long allocations() { return g_allocations.load(); }

}  // namespace mixme::test_support

void* operator new(std::size_t size) {
  mixme::test_support::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
