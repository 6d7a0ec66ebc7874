#pragma once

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

}  // namespace pcl_greenseg
