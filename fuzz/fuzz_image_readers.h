#pragma once

// The check both image targets (PNG, TIFF) make of a file: each reader either refuses it or
// returns pixels that fill the size it reports.

#include <cstddef>
#include <cstdlib>
#include <string>

#include "pcl_greenseg/io/depth_image_io.h"

namespace greenseg_fuzz {

inline void readImageBothWays(const std::string& path) {
  std::string error;
  pcl_greenseg::DepthImage depth;
  if (pcl_greenseg::loadDepthImage(path, depth, error) &&
      depth.data.size() != std::size_t{depth.width} * depth.height)
    std::abort();
  pcl_greenseg::ColorImage color;
  if (pcl_greenseg::loadColorImage(path, color, error) &&
      color.rgb.size() != std::size_t{3} * color.width * color.height)
    std::abort();
}

}  // namespace greenseg_fuzz
