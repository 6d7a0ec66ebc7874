#pragma once

#include <cstddef>

namespace pcl_greenseg {

/// Prepares the heap of a process for frames (Linux with glibc; elsewhere nothing). Every
/// pcl_greenseg tool calls it first; a program of one's own (or Python, through
/// pcl_greenseg.prepare_heap()) may call it once at its start, before its large buffers:
/// - buffers up to 32 MiB come from the heap and freed memory stays there, so that a stream
///   reuses its frames' memory instead of mapping fresh pages for each (M_MMAP_THRESHOLD,
///   M_TRIM_THRESHOLD);
/// - the heap grows once by 256 MiB of address space advised for transparent huge pages
///   (MADV_HUGEPAGE; the kernel's "madvise" mode, Debian's default), so a first frame takes
///   one page fault per 2 MiB instead of per 4 KiB. On the 2-core VM of docs/box.md a
///   640x480 box frame took 122 ms first and 30 ms after; page faults were the difference.
/// Memory is only committed where it is touched. Set PCL_GREENSEG_PLAIN_HEAP=1 to skip.
/// Returns true when the huge-page advice was taken.
bool prepareProcessHeap();

/// Whether prepareProcessHeap has prepared this process's heap (so freed memory stays).
bool processHeapPrepared();

/// Writes `bytes` of fresh heap now and hands it back to the heap, where it stays: a first
/// frame's buffers then land on pages the kernel has already mapped and zeroed, and the
/// process pays that once at its start instead of in its first frame (the common practice of
/// real-time programs, which fault their memory in before their loop). For the bytes of a
/// frame, GreenSegPipeline::firstFrameHeapBytes. Only after prepareProcessHeap: on glibc's
/// default settings freed blocks this large go back to the kernel. The blocks are below the
/// prepared mmap threshold, so they come from the main heap. Returns the bytes written
/// (0 when the heap was not prepared, or not Linux with glibc).
std::size_t prefaultProcessHeap(std::size_t bytes);

/// Advises the whole 2 MiB pages inside [begin, begin + bytes) for transparent huge pages
/// (MADV_HUGEPAGE, Linux; elsewhere nothing). For memory that nothing has touched yet: its
/// first touch then faults in 2 MiB at a time instead of 4 KiB. False when nothing was
/// advised (too small, not Linux, or the kernel refused).
bool adviseHugePages(const void* begin, std::size_t bytes);

/// Reserves room for n elements in `buffer` (a std::vector) and, when that takes a new
/// block, advises the block for huge pages before anything is written to it: a first
/// frame's large buffers then cost a few page faults whatever heap the process has
/// (Python's default included; prepareProcessHeap does the same for the whole heap of a
/// tool). On a VM of 2026 a 4 KiB fault cost about 10 us: 2,400 of them for one 640x480
/// cloud. Nothing when `buffer` holds n already (every frame after the first).
template <typename Vector>
void reserveOnHugePages(Vector& buffer, std::size_t n) {
  if (buffer.capacity() >= n) return;
  buffer.reserve(n);
  adviseHugePages(buffer.data(), n * sizeof(typename Vector::value_type));
}

}  // namespace pcl_greenseg
