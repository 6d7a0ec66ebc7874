#pragma once

#include <chrono>

#include "pcl_greenseg/common/process_heap.h"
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
  // A cloud whose width x height disagrees with its size is treated as unorganized.
  if (static_cast<std::size_t>(input.width) * input.height != input.size()) {
    cloud.width = static_cast<std::uint32_t>(input.size());
    cloud.height = 1;
  }
  // Each point written once, as it is made: resize() would first write every new point of
  // a first frame with the default one (10 MB at 640x480) and then this loop again.
  auto& points = cloud.points;
  points.clear();
  reserveOnHugePages(points, input.size());
  const Eigen::Isometry3f transform = extrinsics_.value_or(Eigen::Isometry3f::Identity());
  for (const auto& in : input) {
    const Eigen::Vector3f p = transform * in.getVector3fMap();  // Eq. 1
    points.emplace_back(p.x(), p.y(), p.z(), 0U);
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
