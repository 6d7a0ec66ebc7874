// The PCD loader every tool uses (src/io/pcd_io.cpp loadPCD, then toXYZL), not PCL's reader.

#include "fuzz_common.h"
#include "pcl_greenseg/io/pcd_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = greenseg_fuzz::inputFile().write(data, size, "input.pcd");
  std::string error;
  pcl_greenseg::PCDCloud cloud;
  if (!pcl_greenseg::loadPCD(path, cloud, error)) return 0;
  pcl::PointCloud<pcl::PointXYZL> xyzl;
  if (pcl_greenseg::toXYZL(cloud.blob, xyzl, error) &&
      xyzl.size() != std::size_t{xyzl.width} * xyzl.height)
    std::abort();
  return 0;
}
