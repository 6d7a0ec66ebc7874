#include "pcl_greenseg/common/process_heap.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__linux__) && defined(__GLIBC__)
#include <malloc.h>
#include <unistd.h>
#endif

namespace pcl_greenseg {

namespace {
std::atomic<bool> heap_prepared{false};
}  // namespace

bool processHeapPrepared() { return heap_prepared.load(); }

bool prepareProcessHeap() {
#if defined(__linux__) && defined(__GLIBC__)
  const char* plain = std::getenv("PCL_GREENSEG_PLAIN_HEAP");
  if (plain && *plain && *plain != '0') return false;
  constexpr int kLargestFromHeap = 32 << 20;  // glibc's upper limit for M_MMAP_THRESHOLD
  constexpr int kReserve = 256 << 20;
  constexpr std::uintptr_t kHugePage = 2U << 20;
  mallopt(M_MMAP_THRESHOLD, kLargestFromHeap);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  heap_prepared = true;
  // The next growth of the main heap takes kReserve more: make it now, with a block larger
  // than the free space on top, and advise the new range before anything touches it.
  mallopt(M_TOP_PAD, kReserve);
  const auto before = reinterpret_cast<std::uintptr_t>(sbrk(0));
  void* probe = std::malloc(4U << 20);
  const auto after = reinterpret_cast<std::uintptr_t>(sbrk(0));
  mallopt(M_TOP_PAD, 128 << 10);  // glibc's default again for later growth
  bool advised = false;
  const std::uintptr_t begin = (before + kHugePage - 1) & ~(kHugePage - 1);
  if (probe && after > begin + kHugePage)
    advised = madvise(reinterpret_cast<void*>(begin), after - begin, MADV_HUGEPAGE) == 0;
  std::free(probe);
  return advised;
#else
  return false;
#endif
}

std::size_t prefaultProcessHeap(std::size_t bytes) {
#if defined(__linux__) && defined(__GLIBC__)
  if (!processHeapPrepared() || bytes == 0) return 0;
  // Blocks under the prepared 32 MiB mmap threshold, held together so that each comes from
  // fresh heap and not from the one freed before it; freed, they join the heap's top again.
  constexpr std::size_t kBlock = 8U << 20, kPage = 4096;
  std::vector<void*> blocks;
  blocks.reserve(bytes / kBlock + 1);
  std::size_t written = 0;
  while (written < bytes) {
    const std::size_t size = std::min(kBlock, bytes - written);
    void* block = std::malloc(size);
    if (block == nullptr) break;
    // One write a page faults it in (the kernel zeroes it whole). Volatile: a plain store
    // to memory freed unread, or a memset of zeros (calloc to the compiler, which takes
    // fresh heap as zero and writes nothing), would not reach the page.
    auto* const bytes_of = static_cast<volatile unsigned char*>(block);
    for (std::size_t at = 0; at < size; at += kPage) bytes_of[at] = 0;
    blocks.push_back(block);
    written += size;
  }
  for (auto it = blocks.rbegin(); it != blocks.rend(); ++it) std::free(*it);
  return written;
#else
  (void)bytes;
  return 0;
#endif
}

bool adviseHugePages(const void* begin, std::size_t bytes) {
#if defined(__linux__)
  constexpr std::uintptr_t kHugePage = 2U << 20;
  const auto first = reinterpret_cast<std::uintptr_t>(begin);
  const std::uintptr_t from = (first + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t to = (first + bytes) & ~(kHugePage - 1);
  if (begin == nullptr || to <= from) return false;
  return madvise(reinterpret_cast<void*>(from), to - from, MADV_HUGEPAGE) == 0;
#else
  (void)begin;
  (void)bytes;
  return false;
#endif
}

}  // namespace pcl_greenseg
