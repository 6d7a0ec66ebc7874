#pragma once

// Heap accounting for pcl_greenseg_bench. bench_memory.cpp replaces the C allocator
// (malloc, free, calloc, realloc and the aligned variants) of the executable it is linked
// into with counting wrappers around glibc's own. That level and not operator new, because
// pcl::PointCloud and Eigen keep their buffers with Eigen::aligned_allocator, which calls
// malloc directly; operator new reaches malloc too, so every heap byte passes here.
// Bytes are malloc_usable_size bytes (what the allocator really hands out).

#include <cstdint>

namespace pcl_greenseg::tools {

/// Heap bytes in use right now.
std::int64_t heapInUse();

/// False when the counting allocator is not the one in use (e.g. not linked in): the
/// figures below are then meaningless.
bool heapCountingActive();

/// Measures one section of code, e.g. one frame: the highest heap level reached above the
/// level at construction, and the number of allocations. Restarts the global peak, so only
/// one probe may be open at a time.
class HeapProbe {
 public:
  HeapProbe();
  /// Peak heap bytes in use since construction, above the level at construction.
  std::int64_t peakAbove() const;
  /// Heap bytes in use now, above the level at construction.
  std::int64_t heldAbove() const;
  /// malloc, calloc, realloc and aligned allocations since construction.
  std::uint64_t allocations() const;

 private:
  std::int64_t start_bytes_;
  std::uint64_t start_allocations_;
};

}  // namespace pcl_greenseg::tools
