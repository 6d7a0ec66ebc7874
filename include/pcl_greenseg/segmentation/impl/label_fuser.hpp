#pragma once

#include <cmath>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/segmentation/label_fuser.h"

namespace pcl_greenseg {

template <typename PointT>
void LabelFuser<PointT>::applyFilter(pcl::PointCloud<PointT>& output) {
  output = *this->input_;
  relabel(output);
}

template <typename PointT>
void LabelFuser<PointT>::fuseInPlace(pcl::PointCloud<PointT>& cloud) {
  if (!this->initCompute()) return;
  if (&cloud != this->input_.get()) {
    PCL_ERROR("[pcl_greenseg::LabelFuser::fuseInPlace] the cloud must be the input.\n");
  } else {
    relabel(cloud);
  }
  this->deinitCompute();
}

template <typename PointT>
void LabelFuser<PointT>::relabel(pcl::PointCloud<PointT>& output) {
  obstacles_.clear();
  const bool has_normals = normals_ && normals_->size() == this->input_->size();
  auto& verified = verified_;  // kept between calls: no allocation per frame
  verified.assign(this->input_->size(), 0);
  for (const auto i : region_)
    if (i >= 0 && static_cast<std::size_t>(i) < verified.size()) verified[i] = 1;

  for (const auto i : *this->indices_) {
    auto& point = output[i];
    const Label base = labelFromValue(point.label);
    if (base == Label::kObstacle) {
      obstacles_.push_back(i);
      continue;
    }
    if (base != Label::kGround || verified[i]) continue;
    // Rejected ground (Eq. 21).
    bool noise = true;
    if (has_normals) {
      const pcl::Normal& m = (*normals_)[i];
      noise =
          !std::isfinite(m.normal_x) || !std::isfinite(m.curvature) || m.curvature > kappa_noise_;
    }
    point.label = toValue(noise ? Label::kNoise : Label::kObstacle);
    if (!noise || obstacles_include_noise_) obstacles_.push_back(i);
  }
}

}  // namespace pcl_greenseg
