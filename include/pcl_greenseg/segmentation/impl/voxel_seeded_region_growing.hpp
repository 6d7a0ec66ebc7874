#pragma once

#include <algorithm>
#include <cmath>

#include "pcl_greenseg/features/voxel_key.h"
#include "pcl_greenseg/filters/normal_consistency_filter.h"
#include "pcl_greenseg/segmentation/seeded_region_growing.h"
#include "pcl_greenseg/segmentation/voxel_seeded_region_growing.h"

namespace pcl_greenseg {

template <typename PointT>
void VoxelSeededRegionGrowing<PointT>::setParameters(const GreenSegParameters& parameters) {
  h_ground_ = static_cast<float>(parameters.max_surface_height);
  rho_min_ = static_cast<float>(parameters.rho_min);
  r_g_ = static_cast<float>(parameters.r_growing);
  max_step_ = static_cast<float>(parameters.max_step);
  seed_rule_ = parameters.seed_rule;
  seed_band_ = static_cast<float>(parameters.seed_band);
  components_.setParameters(parameters);
}

template <typename PointT>
int VoxelSeededRegionGrowing<PointT>::find(int v) {
  while (parent_[v] != v) {
    parent_[v] = parent_[parent_[v]];  // path halving
    v = parent_[v];
  }
  return v;
}

template <typename PointT>
int VoxelSeededRegionGrowing<PointT>::chooseRoot(pcl::index_t closest, float closest_distance) {
  const auto voxelOfPoint = [this](pcl::index_t i) {
    const auto it = std::find_if(keyed_.begin(), keyed_.end(),
                                 [i](const auto& entry) { return entry.second == i; });
    return voxel_of_[static_cast<std::size_t>(it - keyed_.begin())];
  };
  const int closest_root = find(voxelOfPoint(closest));
  if (seed_rule_ == SeedRule::kClosest) return closest_root;
  const float band_limit = closest_distance + seed_band_;
  in_band_.assign(parent_.size(), 0);
  for (std::size_t k = 0; k < keyed_.size(); ++k)
    if (distanceToRobot((*input_)[keyed_[k].second]) <= band_limit) ++in_band_[find(voxel_of_[k])];
  // Most candidates in the band; on a tie the closest candidate's component, else the
  // lowest root (the order does not depend on the input's).
  int best = closest_root;
  for (std::size_t v = 0; v < parent_.size(); ++v) {
    const int root = static_cast<int>(v);
    if (parent_[v] != root) continue;
    if (in_band_[v] > in_band_[static_cast<std::size_t>(best)]) best = root;
  }
  return best;
}

template <typename PointT>
void VoxelSeededRegionGrowing<PointT>::segment(pcl::PointIndices& region) {
  region.indices.clear();
  seed_ = -1;
  if (!this->initCompute()) return;
  region.header = input_->header;
  const auto& cloud = *input_;
  if (normals_ && normals_->size() != cloud.size()) {
    PCL_ERROR("[pcl_greenseg::VoxelSeededRegionGrowing] needs one normal per input point.\n");
    this->deinitCompute();
    return;
  }
  // Conditions (i) and (ii) of Eq. 18, as SeededRegionGrowing tests them, then voxels.
  keyed_.clear();

  for (const auto i : *indices_) {
    const Eigen::Vector3f p = cloud[i].getVector3fMap();
    if (!p.allFinite() || std::abs(plane_.signedDistance(p)) > h_ground_) continue;
    if (normals_ && !(normalConsistency((*normals_)[i], plane_.normal) >= rho_min_)) continue;
    keyed_.emplace_back(voxelKey(voxelBin(p.x(), voxel_size_), voxelBin(p.y(), voxel_size_),
                                 voxelBin(p.z(), voxel_size_)),
                        i);
  }
  std::sort(keyed_.begin(), keyed_.end());
  keyed_.erase(std::unique(keyed_.begin(), keyed_.end()), keyed_.end());
  if (keyed_.empty()) {
    this->deinitCompute();
    return;
  }
  voxel_of_.resize(keyed_.size());
  centroids_->clear();
  mean_delta_.clear();
  for (std::size_t k = 0; k < keyed_.size();) {
    std::size_t end = k;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double delta = 0.0;
    for (; end < keyed_.size() && keyed_[end].first == keyed_[k].first; ++end) {
      const Eigen::Vector3f p = cloud[keyed_[end].second].getVector3fMap();
      sum += p.cast<double>();
      delta += plane_.signedDistance(p);
      voxel_of_[end] = static_cast<int>(centroids_->size());
    }
    const double n = static_cast<double>(end - k);
    pcl::PointXYZ centroid;
    centroid.getVector3fMap() = (sum / n).cast<float>();
    centroids_->push_back(centroid);
    mean_delta_.push_back(static_cast<float>(delta / n));
    k = end;
  }
  // Eq. 18 (iii) between voxels: centroids within r_g (and the step limit).
  parent_.resize(centroids_->size());
  for (std::size_t v = 0; v < parent_.size(); ++v) parent_[v] = static_cast<int>(v);
  grid_.build(*centroids_, r_g_);
  for (std::size_t v = 0; v < centroids_->size(); ++v) {
    grid_.forEachWithin((*centroids_)[v].getVector3fMap(), [&](std::uint32_t other, float) {
      const auto j = static_cast<std::size_t>(other);
      if (j <= v) return;
      if (max_step_ > 0.0F && std::abs(mean_delta_[v] - mean_delta_[j]) > max_step_) return;
      const int a = find(static_cast<int>(v)), b = find(static_cast<int>(j));
      if (a != b) parent_[std::max(a, b)] = std::min(a, b);
    });
  }
  if (components_.enabled()) {
    components_.reset(parent_.size());
    for (std::size_t k = 0; k < keyed_.size(); ++k)
      components_.add(static_cast<std::size_t>(find(voxel_of_[k])),
                      plane_.signedDistance(cloud[keyed_[k].second].getVector3fMap()));
    components_.finish();
    for (std::size_t k = 0; k < keyed_.size(); ++k)
      if (components_.accepted(static_cast<std::size_t>(find(voxel_of_[k]))))
        region.indices.push_back(keyed_[k].second);
    if (!region.indices.empty()) {
      std::sort(region.indices.begin(), region.indices.end());
      seed_ = closestToRobot(cloud, region.indices);
      this->deinitCompute();
      return;
    }
  }
  float closest_distance = 0.0F;
  members_.clear();
  for (const auto& entry : keyed_) members_.push_back(entry.second);
  const pcl::index_t closest = closestToRobot(cloud, members_, &closest_distance);  // Eq. 17
  const int root = chooseRoot(closest, closest_distance);
  for (std::size_t k = 0; k < keyed_.size(); ++k)
    if (find(voxel_of_[k]) == root) region.indices.push_back(keyed_[k].second);
  std::sort(region.indices.begin(), region.indices.end());
  seed_ = closestToRobot(cloud, region.indices);
  this->deinitCompute();
}

}  // namespace pcl_greenseg
