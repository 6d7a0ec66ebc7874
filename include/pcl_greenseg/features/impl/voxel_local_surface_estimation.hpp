#pragma once

#include <algorithm>
#include <cmath>

#include "pcl_greenseg/features/impl/surface_from_moments.hpp"
#include "pcl_greenseg/features/impl/surface_input.hpp"
#include "pcl_greenseg/features/voxel_key.h"
#include "pcl_greenseg/features/voxel_local_surface_estimation.h"

namespace pcl_greenseg {

template <typename PointT>
VoxelLocalSurfaceEstimation<PointT>::VoxelLocalSurfaceEstimation() {
  this->feature_name_ = "VoxelLocalSurfaceEstimation";
}

template <typename PointT>
bool VoxelLocalSurfaceEstimation<PointT>::initCompute() {
  if (!pcl::PCLBase<PointT>::initCompute()) return false;
  if (!surface_detail::takeInputAsSurface<PointT>(this->getClassName(), this->input_,
                                                  this->surface_, this->fake_surface_,
                                                  this->search_radius_, nullptr)) {
    this->deinitCompute();
    return false;
  }
  if (!(voxel_size_ > 0.0F)) {
    PCL_ERROR("[pcl_greenseg::%s] the voxel size must be positive.\n",
              this->getClassName().c_str());
    this->deinitCompute();
    return false;
  }
  buildVoxels();
  return true;
}

template <typename PointT>
void VoxelLocalSurfaceEstimation<PointT>::buildVoxels() {
  const auto& cloud = *this->input_;
  point_voxel_.assign(cloud.size(), -1);
  keyed_.clear();
  const auto take = [&](pcl::index_t i) {
    const Eigen::Vector3f p = cloud[i].getVector3fMap();
    if (!p.allFinite()) return;
    keyed_.emplace_back(voxelKey(voxelBin(p.x(), voxel_size_), voxelBin(p.y(), voxel_size_),
                                 voxelBin(p.z(), voxel_size_)),
                        i);
  };
  if (surface_indices_) {
    for (const auto i : *surface_indices_)
      if (i >= 0 && static_cast<std::size_t>(i) < cloud.size()) take(i);
  } else {
    for (std::size_t i = 0; i < cloud.size(); ++i) take(static_cast<pcl::index_t>(i));
  }
  std::sort(keyed_.begin(), keyed_.end());  // (key, index): the same voxels in any order
  keyed_.erase(std::unique(keyed_.begin(), keyed_.end()), keyed_.end());
  origin_.setZero();
  if (!keyed_.empty())
    origin_ = cloud[keyed_.front().second].getVector3fMap().template cast<double>();
  moments_.clear();
  centroids_->clear();
  for (std::size_t k = 0; k < keyed_.size();) {
    const std::size_t voxel = centroids_->size();
    moments_.resize(moments_.size() + kChannels, 0.0);
    double* s = &moments_[voxel * kChannels];
    std::size_t end = k;
    for (; end < keyed_.size() && keyed_[end].first == keyed_[k].first; ++end) {
      const pcl::index_t i = keyed_[end].second;
      point_voxel_[i] = static_cast<std::int64_t>(voxel);
      const Eigen::Vector3d q = cloud[i].getVector3fMap().template cast<double>() - origin_;
      s[0] += 1.0;
      s[1] += q.x();
      s[2] += q.y();
      s[3] += q.z();
      s[4] += q.x() * q.x();
      s[5] += q.x() * q.y();
      s[6] += q.x() * q.z();
      s[7] += q.y() * q.y();
      s[8] += q.y() * q.z();
      s[9] += q.z() * q.z();
    }
    pcl::PointXYZ centroid;
    centroid.getVector3fMap() =
        (origin_ + Eigen::Vector3d(s[1], s[2], s[3]) / s[0]).template cast<float>();
    centroids_->push_back(centroid);
    k = end;
  }
  voxel_count_ = centroids_->size();
  grid_.build(*centroids_, this->search_radius_);
}

template <typename PointT>
void VoxelLocalSurfaceEstimation<PointT>::estimateVoxel(std::size_t v, pcl::Normal& out,
                                                        std::uint32_t& count) {
  out = surface_detail::noNormal();
  count = 0;
  // Voxels whose centroid lies within r of this one's: Eq. 10 on the voxel lattice, summed
  // in the grid's fixed order.
  double m[kChannels] = {};
  grid_.forEachWithin((*centroids_)[v].getVector3fMap(), [&](std::uint32_t j, float) {
    const double* s = &moments_[static_cast<std::size_t>(j) * kChannels];
    for (int c = 0; c < kChannels; ++c) m[c] += s[c];
  });
  count = static_cast<std::uint32_t>(m[0]);
  if (count < static_cast<std::uint32_t>(std::max(0, n_neighbors_))) return;
  surface_detail::surfaceOfMoments(m, out);
}

template <typename PointT>
template <typename Write>
void VoxelLocalSurfaceEstimation<PointT>::estimateAll(Write write) {
  voxel_normal_.resize(voxel_count_);
  voxel_count_of_.resize(voxel_count_);
  voxel_done_.assign(voxel_count_, 0);
  for (std::size_t k = 0; k < this->indices_->size(); ++k) {
    const pcl::index_t i = (*this->indices_)[k];
    const std::int64_t v = voxelOf(i);
    if (v < 0) {
      write(k, i, surface_detail::noNormal(), 0U);
      continue;
    }
    const auto voxel = static_cast<std::size_t>(v);
    if (!voxel_done_[voxel]) {
      voxel_done_[voxel] = 1;
      estimateVoxel(voxel, voxel_normal_[voxel], voxel_count_of_[voxel]);
    }
    write(k, i, voxel_normal_[voxel], voxel_count_of_[voxel]);
  }
}

template <typename PointT>
void VoxelLocalSurfaceEstimation<PointT>::computeFeature(PointCloudOut& output) {
  counts_.resize(this->indices_->size());
  estimateAll([&](std::size_t k, pcl::index_t, const pcl::Normal& normal, std::uint32_t count) {
    output[k] = normal;
    counts_[k] = count;
  });
}

template <typename PointT>
void VoxelLocalSurfaceEstimation<PointT>::computeAligned(pcl::PointCloud<pcl::Normal>& normals,
                                                         std::vector<std::uint32_t>* counts) {
  surface_detail::resetAligned(this->input_.get(), normals, counts);
  voxel_count_ = 0;
  if (!initCompute()) return;
  estimateAll([&](std::size_t, pcl::index_t i, const pcl::Normal& normal, std::uint32_t count) {
    normals[i] = normal;
    if (counts) (*counts)[i] = count;
  });
  this->deinitCompute();
}

}  // namespace pcl_greenseg
