#include "tests/support/allocation_counter.h"

#include <atomic>
#include <cstdlib>
#include <new>

#if defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define TELEOP_COUNT_THROUGH_SANITIZER_HOOK 1
#include <sanitizer/allocator_interface.h>
#endif
#endif

namespace {
std::atomic<std::size_t> g_allocations{0};
}

namespace teleop::testing {
std::size_t GlobalAllocationCount() { return g_allocations.load(); }
}  // namespace teleop::testing

#ifdef TELEOP_COUNT_THROUGH_SANITIZER_HOOK
// ThreadSanitizer's runtime defines the global allocation functions itself (a second definition
// does not link), so under it every allocation is counted by the runtime's malloc hook instead,
// which sees operator new and malloc alike: a stricter count than the replacement below.
namespace {
void CountAllocation(const volatile void*, std::size_t) { ++g_allocations; }
void IgnoreFree(const volatile void*) {}
// installed during static initialisation, before a test starts a thread
const int g_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(&CountAllocation, &IgnoreFree);
}  // namespace
#else
// replacements of the global allocation functions for this test binary only
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
// the nothrow forms too (std::stable_sort's temporary buffer takes one): left to the runtime, they
// would allocate with its own operator new and be freed by the free() below, which
// AddressSanitizer reports as a mismatch
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
// and the aligned forms (C++17), for the same reason: libraries we load (Mesa's LLVM) use them
void* operator new(std::size_t size, std::align_val_t alignment) {
  ++g_allocations;
  const std::size_t align = static_cast<std::size_t>(alignment);
  // aligned_alloc wants a multiple of the alignment
  const std::size_t rounded = (size == 0 ? align : (size + align - 1) / align * align);
  if (void* p = std::aligned_alloc(align, rounded)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return operator new(size, alignment);
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  try {
    return operator new(size, alignment);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, std::align_val_t alignment,
                     const std::nothrow_t& tag) noexcept {
  return operator new(size, alignment, tag);
}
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
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
#endif
