#pragma once

#include "pcl_greenseg/calibration/mount_calibration.h"

namespace pcl_greenseg {

template <typename PointT>
void MountCalibration::addFrame(const pcl::PointCloud<PointT>& optical_cloud) {
  // Only x y z matter to a plane; NaNs (no depth) would only be skipped later.
  pooled_.reserve(pooled_.size() + optical_cloud.size());
  for (const PointT& p : optical_cloud) {
    if (!p.getVector3fMap().allFinite()) continue;
    pcl::PointXYZL q;
    q.x = p.x, q.y = p.y, q.z = p.z;
    q.label = 0;
    pooled_.push_back(q);
  }
  ++frames_;
}

}  // namespace pcl_greenseg
