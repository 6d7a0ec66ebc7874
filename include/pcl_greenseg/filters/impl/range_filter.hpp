#pragma once

#include <cmath>

#include "pcl_greenseg/filters/range_filter.h"

namespace pcl_greenseg {

template <typename PointT>
void RangeFilter<PointT>::setParameters(const GreenSegParameters& parameters) {
  min_distance_ = static_cast<float>(parameters.min_distance_filtered);
  max_distance_ = static_cast<float>(parameters.max_distance_filtered);
  d_min_ = static_cast<float>(parameters.radial_min_distance);
  reference_ = parameters.distance_reference;
}

template <typename PointT>
float RangeFilter<PointT>::cameraDistance(const Eigen::Vector3f& p) const {
  const Eigen::Vector3f from_camera = p - camera_to_base_.translation();
  if (reference_ == DistanceReference::kRange) return from_camera.norm();
  return from_camera.dot(camera_to_base_.linear().col(2));
}

template <typename PointT>
void RangeFilter<PointT>::applyFilter(pcl::Indices& indices) {
  indices.clear();
  indices.reserve(this->indices_->size());
  if (this->extract_removed_indices_) this->removed_indices_->clear();
  const float d_min_squared = d_min_ * d_min_;
  for (const auto i : *this->indices_) {
    const PointT& point = (*this->input_)[i];
    const Eigen::Vector3f p = point.getVector3fMap();
    // Non-finite points are removed in both polarities, as pcl::PassThrough does.
    if (!p.allFinite()) {
      if (this->extract_removed_indices_) this->removed_indices_->push_back(i);
      continue;
    }
    const float distance = cameraDistance(p);
    const bool in_range = distance >= min_distance_ && distance <= max_distance_ &&
                          p.x() * p.x() + p.y() * p.y() >= d_min_squared;  // Eq. 2
    if (in_range != this->negative_)
      indices.push_back(i);
    else if (this->extract_removed_indices_)
      this->removed_indices_->push_back(i);
  }
}

}  // namespace pcl_greenseg
