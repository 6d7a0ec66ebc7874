// The heap preparation every tool makes (pcl_greenseg/common/process_heap.h): frames'
// buffers come from a heap advised for transparent huge pages, and freed memory stays for
// the next frame.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/common/process_heap.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"

#if defined(__SANITIZE_ADDRESS__)
#define PCL_GREENSEG_OWN_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PCL_GREENSEG_OWN_ALLOCATOR 1
#endif
#endif

namespace {

/// Whether a mapping holds `address`, and whether it is advised for huge pages.
struct Mapping {
  bool found = false;
  bool huge_advised = false;  ///< VmFlags has "hg" (MADV_HUGEPAGE)
};

Mapping mappingOf(const void* address) {
  const auto at = reinterpret_cast<std::uintptr_t>(address);
  std::ifstream smaps("/proc/self/smaps");
  Mapping mapping;
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t begin = 0, end = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> begin >> dash >> end && dash == '-') {
      inside = at >= begin && at < end;
      mapping.found = mapping.found || inside;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0)
      mapping.huge_advised = (" " + line + " ").find(" hg ") != std::string::npos;
  }
  return mapping;
}

bool transparentHugePagesOffered() {
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string text;
  std::getline(mode, text);
  return text.find("[always]") != std::string::npos || text.find("[madvise]") != std::string::npos;
}

/// Bytes of this process's memory that are resident (faulted in) now.
std::size_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t size = 0, resident = 0;
  statm >> size >> resident;
  return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

constexpr std::size_t kMiB = 1U << 20;

TEST(ProcessHeap, PlainHeapWhenAskedFor) {
  ASSERT_EQ(setenv("PCL_GREENSEG_PLAIN_HEAP", "1", 1), 0);
  EXPECT_FALSE(pcl_greenseg::prepareProcessHeap());
  ASSERT_EQ(unsetenv("PCL_GREENSEG_PLAIN_HEAP"), 0);
}

TEST(ProcessHeap, AFramesBufferLiesOnTheAdvisedHeap) {
#ifdef PCL_GREENSEG_OWN_ALLOCATOR
  GTEST_SKIP() << "the sanitizer's allocator does not use glibc's heap";
#endif
  if (!transparentHugePagesOffered()) GTEST_SKIP() << "no transparent huge pages here";
  ASSERT_TRUE(pcl_greenseg::prepareProcessHeap());
  // 8 MiB: above glibc's default mmap threshold (128 KiB), below the tools' 32 MiB, so it
  // comes from the main heap's advised range and not from a fresh mapping of its own.
  constexpr std::size_t kBytes = 8U << 20;
  const auto allocate = [] {
    return std::unique_ptr<char, void (*)(void*)>(static_cast<char*>(std::malloc(kBytes)),
                                                  std::free);
  };
  auto buffer = allocate();
  ASSERT_NE(buffer, nullptr);
  std::memset(buffer.get(), 1, kBytes);
  const Mapping mapping = mappingOf(buffer.get() + kBytes / 2);
  EXPECT_TRUE(mapping.found);
  EXPECT_TRUE(mapping.huge_advised);
  const auto address = reinterpret_cast<std::uintptr_t>(buffer.get());
  buffer.reset();
  // Freed, the memory stays with the process: the same block again, no fresh pages.
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(allocate().get()), address);
}

TEST(ProcessHeap, NoPrefaultOnAnUnpreparedHeap) {
  // glibc would give the blocks back to the kernel as they are freed.
  EXPECT_FALSE(pcl_greenseg::processHeapPrepared());
  EXPECT_EQ(pcl_greenseg::prefaultProcessHeap(64 * kMiB), 0U);
}

TEST(ProcessHeap, PrefaultedMemoryStaysForTheNextBuffers) {
#ifdef PCL_GREENSEG_OWN_ALLOCATOR
  GTEST_SKIP() << "the sanitizer's allocator does not use glibc's heap";
#endif
  pcl_greenseg::prepareProcessHeap();
  ASSERT_TRUE(pcl_greenseg::processHeapPrepared());
  const std::size_t before = residentBytes();
  EXPECT_EQ(pcl_greenseg::prefaultProcessHeap(64 * kMiB), 64 * kMiB);
  const std::size_t prefaulted = residentBytes();
  EXPECT_GE(prefaulted, before + 60 * kMiB);  // written, not only reserved
  // Buffers of a frame afterwards: no page of theirs is new.
  std::vector<char> a(24 * kMiB, 1), b(24 * kMiB, 2);
  EXPECT_LT(residentBytes(), prefaulted + kMiB);
  EXPECT_EQ(a.back() + b.back(), 3);
}

/// The memory a first frame faults in after prefaultProcessHeap(firstFrameHeapBytes).
std::size_t firstFrameFreshBytes(const pcl_greenseg::GreenSegParameters& parameters) {
  namespace gs = pcl_greenseg;
  const std::string data = std::string(PCL_GREENSEG_TEST_DATA_DIR) + "/mosd/";
  gs::PCDCloud file;
  pcl::PointCloud<pcl::PointXYZL> cloud;
  std::map<std::string, gs::Extrinsics> table;
  std::string error;
  EXPECT_TRUE(gs::loadPCD(data + "learn0.pcd", file, error)) << error;
  EXPECT_TRUE(gs::toXYZL(file.blob, cloud, error)) << error;
  EXPECT_TRUE(gs::loadExtrinsicsTable(data + "extrinsics_calibrated.txt", table, error)) << error;
  gs::GreenSegPipeline pipeline(parameters);
  pipeline.setExtrinsics(table.at("learn0.pcd").cast<float>());
  gs::GreenSegResult result;
  const std::size_t bytes = pipeline.firstFrameHeapBytes(cloud.size());
  EXPECT_EQ(gs::prefaultProcessHeap(bytes), bytes);
  const std::size_t before = residentBytes();
  pipeline.compute(cloud, result);
  EXPECT_GT(result.region_points, 100000U);  // a real frame's work
  return residentBytes() - before;
}

// A first frame's memory otherwise: about 44 MiB (-realtime) and 80 MiB (exact) of fresh
// pages, which the kernel zeroes inside the frame (docs/speed.md, "First frames").
TEST(FirstFrame, APrefaultedRealTimeFrameFaultsInNoFreshMemory) {
#ifdef PCL_GREENSEG_OWN_ALLOCATOR
  GTEST_SKIP() << "the sanitizer's allocator does not use glibc's heap";
#endif
  pcl_greenseg::prepareProcessHeap();
  EXPECT_LT(firstFrameFreshBytes(pcl_greenseg::realTimeParameters({})), 2 * kMiB);
}

TEST(FirstFrame, APrefaultedExactFrameFaultsInNoFreshMemory) {
#ifdef PCL_GREENSEG_OWN_ALLOCATOR
  GTEST_SKIP() << "the sanitizer's allocator does not use glibc's heap";
#endif
  pcl_greenseg::prepareProcessHeap();
  EXPECT_LT(firstFrameFreshBytes(pcl_greenseg::GreenSegParameters()), 2 * kMiB);
}

TEST(HugePageAdvice, AReservedFrameBufferIsAdvisedBeforeItIsWritten) {
#ifdef PCL_GREENSEG_OWN_ALLOCATOR
  GTEST_SKIP() << "the sanitizer's allocator maps its own memory";
#endif
  if (!transparentHugePagesOffered()) GTEST_SKIP() << "no transparent huge pages here";
  // 16 MiB on the process's own heap (this test does not prepare it): a mapping of its own,
  // not advised, unless reserveOnHugePages advises it.
  std::vector<float> buffer;
  pcl_greenseg::reserveOnHugePages(buffer, 4U << 20);
  ASSERT_GE(buffer.capacity(), 4U << 20);
  EXPECT_TRUE(buffer.empty());
  buffer.resize(4U << 20, 1.0F);
  const Mapping mapping = mappingOf(buffer.data() + (2U << 20));
  EXPECT_TRUE(mapping.found);
  EXPECT_TRUE(mapping.huge_advised);
  // A frame that fits keeps the block and what it holds.
  const float* block = buffer.data();
  pcl_greenseg::reserveOnHugePages(buffer, 1U << 20);
  EXPECT_EQ(buffer.data(), block);
  EXPECT_EQ(buffer.size(), 4U << 20);
  EXPECT_EQ(buffer.back(), 1.0F);
}

TEST(HugePageAdvice, NothingWithoutAWholeHugePage) {
  EXPECT_FALSE(pcl_greenseg::adviseHugePages(nullptr, 8U << 20));
  std::vector<char> small(1U << 20);
  EXPECT_FALSE(pcl_greenseg::adviseHugePages(small.data(), small.size()));
}

}  // namespace
