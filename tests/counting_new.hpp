// The global operator new (every form) replaced by one that counts the calls made while a
// thread-local flag is set, and forwards to malloc — for the tests that assert how many
// allocations a piece of code makes (tests/test_flight_allocations.cpp,
// tests/test_sample_allocations.cpp). Include it from exactly one source file of a test
// executable: it defines the replacements. SUNDIALS allocates with malloc and is not counted
// (that it creates no object after the first flight is tests/test_integrator_session.cpp's check).
// BALSIM_ALLOC_TRACE=1 in the environment prints the stack of each counted allocation.
#pragma once

#include <execinfo.h>
#include <unistd.h>

#include <cstddef>
#include <cstdlib>
#include <new>

namespace balsim::testing {
inline thread_local bool g_counting = false;
inline thread_local long g_allocations = 0;
inline const bool g_trace = std::getenv("BALSIM_ALLOC_TRACE") != nullptr;

inline void* counted_malloc(std::size_t n, std::size_t align = 0) {
  if (g_counting) {
    ++g_allocations;
    if (g_trace) {
      g_counting = false;
      void* frames[32];
      const int k = backtrace(frames, 32);
      static const char kHeader[] = "== counted allocation\n";
      (void)!write(2, kHeader, sizeof kHeader - 1);
      backtrace_symbols_fd(frames, k, 2);
      g_counting = true;
    }
  }
  if (n == 0) n = 1;
  return align > alignof(std::max_align_t) ? std::aligned_alloc(align, (n + align - 1) / align * align) : std::malloc(n);
}

/// Operator-new calls made by f() on this thread.
template <class F>
long allocations_in(F&& f) {
  const long before = g_allocations;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations - before;
}
}  // namespace balsim::testing

void* operator new(std::size_t n) {
  if (void* p = balsim::testing::counted_malloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return balsim::testing::counted_malloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return balsim::testing::counted_malloc(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  if (void* p = balsim::testing::counted_malloc(n, static_cast<std::size_t>(a))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
// GCC warns (-Wmismatched-new-delete) that free() does not match operator new: it does here,
// both are replaced together.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
