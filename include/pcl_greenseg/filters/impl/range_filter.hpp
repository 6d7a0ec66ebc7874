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
  pcl::Indices* const removed =
      this->extract_removed_indices_ ? this->removed_indices_.get() : nullptr;
  if (removed != nullptr) removed->clear();
  // Everything the loop reads held in locals: push_back may write anywhere as far as the
  // compiler knows, and through the members it reloaded them at every point.
  const PointT* const points = this->input_->data();
  const bool negative = this->negative_;
  const float min_distance = min_distance_, max_distance = max_distance_;
  const float d_min_squared = d_min_ * d_min_;
  const Eigen::Vector3f camera = camera_to_base_.translation();
  const Eigen::Vector3f optical_axis = camera_to_base_.linear().col(2);
  const bool range = reference_ == DistanceReference::kRange;
  for (const auto i : *this->indices_) {
    const Eigen::Vector3f p = points[i].getVector3fMap();
    // Non-finite points are removed in both polarities, as pcl::PassThrough does.
    if (!p.allFinite()) {
      if (removed != nullptr) removed->push_back(i);
      continue;
    }
    const Eigen::Vector3f from_camera = p - camera;  // as cameraDistance
    const float distance = range ? from_camera.norm() : from_camera.dot(optical_axis);
    const bool in_range = distance >= min_distance && distance <= max_distance &&
                          p.x() * p.x() + p.y() * p.y() >= d_min_squared;  // Eq. 2
    if (in_range != negative)
      indices.push_back(i);
    else if (removed != nullptr)
      removed->push_back(i);
  }
}

}  // namespace pcl_greenseg
