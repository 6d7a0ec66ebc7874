#pragma once

#include <pcl/common/angles.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>

#include "pcl_greenseg/segmentation/sac_plane_ground_segmentation.h"

namespace pcl_greenseg {

template <typename PointT>
bool SacPlaneGroundSegmentation<PointT>::segment(pcl::PointIndices& ground,
                                                 pcl::ModelCoefficients& coefficients) {
  ground.indices.clear();
  coefficients.values.clear();
  plane_found_ = false;
  in_ground_.clear();
  if (!this->initCompute()) return false;
  ground.header = coefficients.header = input_->header;

  // PCL's plane model does not skip NaN points, and the default indices of an organized
  // cloud include its holes.
  finite_->clear();
  for (const auto i : *indices_)
    if ((*input_)[i].getVector3fMap().allFinite()) finite_->push_back(i);
  in_ground_.assign(input_->size(), 0);

  if (finite_->size() >= 3) {
    sac_.setInputCloud(input_);
    sac_.setIndices(finite_);
    sac_.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
    sac_.setMethodType(pcl::SAC_RANSAC);
    sac_.setAxis(Eigen::Vector3f::UnitZ());
    sac_.setEpsAngle(pcl::deg2rad(parameters_.max_incline));    // Eq. 4
    sac_.setDistanceThreshold(parameters_.max_surface_height);  // Eq. 6's band
    sac_.setMaxIterations(parameters_.ransac_iterations);
    sac_.setOptimizeCoefficients(true);
    // Parallel RANSAC keeps whichever thread's hypothesis wins the race.
    sac_.setNumberOfThreads(-1);
    pcl::ModelCoefficients raw;
    sac_.segment(ground, raw);
    GroundPlane plane;
    // PCL's eps check is skipped for eps = 0 and not applied to the refit; a refit that
    // leaves the cone empties the inliers. Both are checked here so "found" means Eq. 4.
    plane_found_ = !ground.indices.empty() && GroundPlane::fromCoefficients(raw, plane) &&
                   plane.inclineDegrees() <= parameters_.max_incline;
    if (plane_found_) plane_ = plane;
  }
  if (plane_found_) {
    coefficients = plane_.toCoefficients();
    coefficients.header = input_->header;
    for (const auto i : ground.indices) in_ground_[static_cast<std::size_t>(i)] = 1;
  } else {
    ground.indices.clear();
  }
  this->deinitCompute();
  return plane_found_;
}

template <typename PointT>
void SacPlaneGroundSegmentation<PointT>::applyLabels(PointCloud& cloud) const {
  if (indices_)
    applyGroundSetLabels(cloud, *indices_, in_ground_, plane_found_ ? &plane_ : nullptr,
                         parameters_);
}

}  // namespace pcl_greenseg
