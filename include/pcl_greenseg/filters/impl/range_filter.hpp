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
  pcl::Indices* const removed =
      this->extract_removed_indices_ ? this->removed_indices_.get() : nullptr;
  if (removed != nullptr) removed->clear();
  // The cloud and the test held in locals: push_back may write anywhere as far as the
  // compiler knows, and through the members it reloaded them at every point.
  const PointT* const points = this->input_->data();
  const bool negative = this->negative_;
  const Test in_range = test();
  if (removed == nullptr && !negative && this->fake_indices_) {
    // Every point in index order and only the kept ones wanted (the pipeline's case): each
    // index is written where the next kept one goes and counted if kept, with no branch on
    // the point, in a buffer of all points cut to size after (the last frame's size kept:
    // only the rest is filled).
    const std::size_t n = this->input_->size();
    indices.resize(n);
    pcl::index_t* const out = indices.data();
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i) {
      out[kept] = static_cast<pcl::index_t>(i);
      kept += in_range(points[i].getVector3fMap()) ? 1U : 0U;  // Eq. 2
    }
    indices.resize(kept);
    return;
  }
  indices.clear();
  indices.reserve(this->indices_->size());
  for (const auto i : *this->indices_) {
    const Eigen::Vector3f p = points[i].getVector3fMap();
    // Non-finite points are removed in both polarities, as pcl::PassThrough does.
    if (!p.allFinite()) {
      if (removed != nullptr) removed->push_back(i);
      continue;
    }
    if (in_range(p) != negative)  // Eq. 2
      indices.push_back(i);
    else if (removed != nullptr)
      removed->push_back(i);
  }
}

}  // namespace pcl_greenseg
