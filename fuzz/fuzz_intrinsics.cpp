// Intrinsics files (src/io/intrinsics_io.cpp): ROS camera_info YAML, the library's JSON, OpenCV
// and PCL XML, with and without a known image size. Every accepted result must validate().

#include "fuzz_common.h"
#include "pcl_greenseg/io/intrinsics_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = greenseg_fuzz::inputFile().write(data, size);
  std::string error;
  pcl_greenseg::CameraIntrinsics intrinsics;
  if (pcl_greenseg::loadIntrinsics(path, intrinsics, error) && !intrinsics.validate().empty())
    std::abort();
  pcl_greenseg::CameraIntrinsics sized;
  if (pcl_greenseg::loadIntrinsics(path, 640, 480, sized, error) &&
      (!sized.validate().empty() || sized.width != 640 || sized.height != 480))
    std::abort();
  return 0;
}
