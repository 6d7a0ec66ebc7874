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
  const DistanceReference reference = reference_;
  for (const auto i : *this->indices_) {
    const Eigen::Vector3f p = points[i].getVector3fMap();
    // Non-finite points are removed in both polarities, as pcl::PassThrough does.
    if (!p.allFinite()) {
      if (removed != nullptr) removed->push_back(i);
      continue;
    }
    const float distance = distanceFrom(p - camera, optical_axis, reference);
    const bool in_range = distance >= min_distance && distance <= max_distance &&
                          p.x() * p.x() + p.y() * p.y() >= d_min_squared;  // Eq. 2
    if (in_range != negative)
      indices.push_back(i);
    else if (removed != nullptr)
      removed->push_back(i);
  }
}

}  // namespace pcl_greenseg
