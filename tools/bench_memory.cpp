// Counting replacements of glibc's allocator entry points (see bench_memory.h). glibc
// supports replacing malloc this way: the executable's definitions take precedence for every
// shared library, libstdc++'s operator new included, and __libc_malloc & co. stay available
// as the real allocator. Single counters with relaxed atomics: cheap, and correct if a
// library happens to allocate from another thread.

#include "bench_memory.h"

#include <malloc.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>

// glibc's own allocator entry points, which the replacements below forward to; their names
// are reserved because they belong to the C library.
// NOLINTBEGIN(bugprone-reserved-identifier)
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* pointer);
}
// NOLINTEND(bugprone-reserved-identifier)

namespace {

// Constant-initialised: valid before any constructor runs (the loader allocates early).
std::atomic<std::int64_t> g_bytes{0};
std::atomic<std::int64_t> g_peak{0};
std::atomic<std::uint64_t> g_allocations{0};

void added(void* pointer) {
  if (pointer == nullptr) return;
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const auto bytes = static_cast<std::int64_t>(malloc_usable_size(pointer));
  const auto now = g_bytes.fetch_add(bytes, std::memory_order_relaxed) + bytes;
  auto peak = g_peak.load(std::memory_order_relaxed);
  while (now > peak && !g_peak.compare_exchange_weak(peak, now, std::memory_order_relaxed)) {
  }
}

void removed(void* pointer) {
  if (pointer == nullptr) return;
  g_bytes.fetch_sub(static_cast<std::int64_t>(malloc_usable_size(pointer)),
                    std::memory_order_relaxed);
}

}  // namespace

extern "C" {

void* malloc(std::size_t size) noexcept {
  void* pointer = __libc_malloc(size);
  added(pointer);
  return pointer;
}

void free(void* pointer) noexcept {
  removed(pointer);
  __libc_free(pointer);
}

void* calloc(std::size_t count, std::size_t size) noexcept {
  void* pointer = __libc_calloc(count, size);
  added(pointer);
  return pointer;
}

void* realloc(void* pointer, std::size_t size) noexcept {
  const auto old_bytes = static_cast<std::int64_t>(malloc_usable_size(pointer));
  void* moved = __libc_realloc(pointer, size);
  if (moved == nullptr) {
    if (size == 0 && pointer != nullptr) g_bytes.fetch_sub(old_bytes, std::memory_order_relaxed);
    return moved;  // failed (the block is untouched) or freed
  }
  g_bytes.fetch_sub(old_bytes, std::memory_order_relaxed);
  added(moved);
  return moved;
}

void* reallocarray(void* pointer, std::size_t count, std::size_t size) noexcept {
  std::size_t bytes = 0;
  if (__builtin_mul_overflow(count, size, &bytes)) {
    errno = ENOMEM;
    return nullptr;
  }
  return realloc(pointer, bytes);
}

void* memalign(std::size_t alignment, std::size_t size) noexcept {
  void* pointer = __libc_memalign(alignment, size);
  added(pointer);
  return pointer;
}

void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  return memalign(alignment, size);
}

int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* pointer = memalign(alignment, size);
  if (pointer == nullptr) return ENOMEM;
  *out = pointer;
  return 0;
}

void* valloc(std::size_t size) noexcept {
  return memalign(static_cast<std::size_t>(sysconf(_SC_PAGESIZE)), size);
}

void* pvalloc(std::size_t size) noexcept {
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  return memalign(page, (size + page - 1) / page * page);
}

}  // extern "C"

namespace pcl_greenseg::tools {

std::int64_t heapInUse() { return g_bytes.load(std::memory_order_relaxed); }

bool heapCountingActive() {
  // Through a volatile pointer: the compiler may not elide the malloc/free pair.
  void* (*volatile allocate)(std::size_t) = std::malloc;
  const auto before = g_allocations.load(std::memory_order_relaxed);
  void* pointer = allocate(64);
  const bool counted = g_allocations.load(std::memory_order_relaxed) != before;
  std::free(pointer);
  return counted;
}

HeapProbe::HeapProbe()
    : start_bytes_(g_bytes.load(std::memory_order_relaxed)),
      start_allocations_(g_allocations.load(std::memory_order_relaxed)) {
  g_peak.store(start_bytes_, std::memory_order_relaxed);
}

std::int64_t HeapProbe::peakAbove() const {
  return g_peak.load(std::memory_order_relaxed) - start_bytes_;
}

std::int64_t HeapProbe::heldAbove() const {
  return g_bytes.load(std::memory_order_relaxed) - start_bytes_;
}

std::uint64_t HeapProbe::allocations() const {
  return g_allocations.load(std::memory_order_relaxed) - start_allocations_;
}

}  // namespace pcl_greenseg::tools
