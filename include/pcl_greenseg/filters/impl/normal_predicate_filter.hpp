#pragma once

#include <cmath>

#include "pcl_greenseg/filters/normal_predicate_filter.h"

namespace pcl_greenseg {

template <typename PointT>
void NormalPredicateFilter<PointT>::applyFilter(pcl::Indices& indices) {
  indices.clear();
  if (this->extract_removed_indices_) this->removed_indices_->clear();
  if (!normals_ || normals_->size() != this->input_->size()) {
    PCL_ERROR("[pcl_greenseg::%s] needs one normal per input point (%zu normals, %zu points).\n",
              this->getClassName().c_str(), normals_ ? normals_->size() : std::size_t{0},
              this->input_->size());
    if (this->extract_removed_indices_) *this->removed_indices_ = *this->indices_;
    return;
  }
  indices.reserve(this->indices_->size());
  for (const auto i : *this->indices_) {
    const pcl::Normal& normal = (*normals_)[i];
    if (hasSurface(normal) && passes((*this->input_)[i], normal) != this->negative_)
      indices.push_back(i);
    else if (this->extract_removed_indices_)
      this->removed_indices_->push_back(i);
  }
}

}  // namespace pcl_greenseg
