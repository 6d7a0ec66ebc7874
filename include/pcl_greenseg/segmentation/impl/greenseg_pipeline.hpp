#pragma once

#include <chrono>

#include "pcl_greenseg/segmentation/greenseg_pipeline.h"

namespace pcl_greenseg {

template <typename PointInT>
void GreenSegPipeline::compute(const pcl::PointCloud<PointInT>& input,
                               GreenSegResult& result) const {
  const auto start = std::chrono::steady_clock::now();
  auto& cloud = *result.cloud;
  cloud.header = input.header;
  cloud.width = input.width;
  cloud.height = input.height;
  cloud.is_dense = input.is_dense;
  cloud.sensor_origin_ = input.sensor_origin_;
  cloud.sensor_orientation_ = input.sensor_orientation_;
  cloud.resize(input.size());
  // A cloud whose width x height disagrees with its size is treated as unorganized.
  if (static_cast<std::size_t>(input.width) * input.height != input.size()) {
    cloud.width = static_cast<std::uint32_t>(input.size());
    cloud.height = 1;
  }
  const Eigen::Isometry3f transform = extrinsics_.value_or(Eigen::Isometry3f::Identity());
  for (std::size_t i = 0; i < input.size(); ++i) {
    cloud[i].getVector3fMap() = transform * input[i].getVector3fMap();  // Eq. 1
    cloud[i].label = 0;
  }
  if (extrinsics_) {
    // The written PCD's VIEWPOINT then records where the camera was in base_link.
    cloud.sensor_origin_.head<3>() = extrinsics_->translation();
    cloud.sensor_origin_.w() = 1.0F;
    cloud.sensor_orientation_ = Eigen::Quaternionf(extrinsics_->linear());
  }
  run(result,
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
}

}  // namespace pcl_greenseg
