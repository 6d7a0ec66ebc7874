#include "pcl_greenseg/common/process_heap.h"

#include <cstdint>
#include <cstdlib>

#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__linux__) && defined(__GLIBC__)
#include <malloc.h>
#include <unistd.h>
#endif

namespace pcl_greenseg {

bool prepareProcessHeap() {
#if defined(__linux__) && defined(__GLIBC__)
  const char* plain = std::getenv("PCL_GREENSEG_PLAIN_HEAP");
  if (plain && *plain && *plain != '0') return false;
  constexpr int kLargestFromHeap = 32 << 20;  // glibc's upper limit for M_MMAP_THRESHOLD
  constexpr int kReserve = 256 << 20;
  constexpr std::uintptr_t kHugePage = 2U << 20;
  mallopt(M_MMAP_THRESHOLD, kLargestFromHeap);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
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
