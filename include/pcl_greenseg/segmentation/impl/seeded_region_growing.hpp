#pragma once

#include <algorithm>
#include <limits>

#include <pcl/search/kdtree.h>

#include "pcl_greenseg/filters/normal_consistency_filter.h"
#include "pcl_greenseg/segmentation/seeded_region_growing.h"

namespace pcl_greenseg {

template <typename PointT>
void SeededRegionGrowing<PointT>::setParameters(const GreenSegParameters& parameters) {
  h_ground_ = static_cast<float>(parameters.max_surface_height);
  rho_min_ = static_cast<float>(parameters.rho_min);
  r_g_ = static_cast<float>(parameters.r_growing);
  max_step_ = static_cast<float>(parameters.max_step);
  seed_rule_ = parameters.seed_rule;
  seed_band_ = static_cast<float>(parameters.seed_band);
  components_.setParameters(parameters);
}

template <typename PointT>
void SeededRegionGrowing<PointT>::segment(pcl::PointIndices& region) {
  region.indices.clear();
  seed_ = -1;
  if (!this->initCompute()) return;
  region.header = input_->header;

  // Conditions (i) and (ii) of Eq. 18 hold for every member, so test them once up front.
  auto eligible = pcl::make_shared<pcl::Indices>();
  for (const auto i : *indices_) {
    const Eigen::Vector3f p = (*input_)[i].getVector3fMap();
    if (!p.allFinite() || std::abs(plane_.signedDistance(p)) > h_ground_) continue;
    if (normals_) {
      if (normals_->size() != input_->size()) {
        PCL_ERROR("[pcl_greenseg::SeededRegionGrowing] needs one normal per input point.\n");
        this->deinitCompute();
        return;
      }
      const pcl::Normal& m = (*normals_)[i];
      if (!(normalConsistency(m, plane_.normal) >= rho_min_)) continue;  // NaN fails too
    }
    eligible->push_back(i);
  }
  if (eligible->empty()) {
    this->deinitCompute();
    return;
  }

  const auto xy_distance = [this](pcl::index_t i) { return distanceToRobot((*input_)[i]); };
  // Eq. 17; the strict comparison keeps the lowest index among equally close candidates.
  float closest_distance = 0.0F;
  const pcl::index_t closest = closestToRobot(*input_, *eligible, &closest_distance);

  pcl::search::KdTree<PointT> tree(false);
  tree.setInputCloud(input_, eligible);
  // component[i] for input index i; -1 = not reached yet.
  std::vector<int> component(input_->size(), -1);
  pcl::Indices neighbours;
  std::vector<float> squared_distances;
  const bool limit_step = max_step_ > 0.0F;
  const auto delta = [this](pcl::index_t i) {
    return plane_.signedDistance((*input_)[i].getVector3fMap());
  };
  const auto grow = [&](pcl::index_t start, int id, pcl::Indices& members) {
    members.clear();
    component[start] = id;
    members.push_back(start);
    for (std::size_t head = 0; head < members.size(); ++head) {
      const pcl::index_t k = members[head];
      tree.radiusSearch((*input_)[k], r_g_, neighbours, squared_distances);
      const float delta_k = limit_step ? delta(k) : 0.0F;
      for (const auto j : neighbours) {  // Eq. 18 (iii): within r_g of a member
        if (component[j] >= 0) continue;
        // Refused here, j may still join through another member.
        if (limit_step && !(std::abs(delta(j) - delta_k) <= max_step_)) continue;
        component[j] = id;
        members.push_back(j);
      }
    }
  };

  pcl::Indices members;
  if (components_.enabled()) {
    // Every component, keyed by its id (in the order of its first candidate).
    int count = 0;
    for (const auto start : *eligible)
      if (component[start] < 0) grow(start, count++, members);
    components_.reset(static_cast<std::size_t>(count));
    for (const auto i : *eligible)
      components_.add(static_cast<std::size_t>(component[i]), delta(i));
    components_.finish();
    for (const auto i : *eligible)
      if (components_.accepted(static_cast<std::size_t>(component[i]))) region.indices.push_back(i);
    if (!region.indices.empty()) {
      std::sort(region.indices.begin(), region.indices.end());
      seed_ = closestToRobot(*input_, region.indices);
      this->deinitCompute();
      return;
    }
    std::fill(component.begin(), component.end(), -1);  // none on the plane: the seed rule
  }
  if (seed_rule_ == SeedRule::kClosest) {
    grow(closest, 0, members);
    region.indices = members;
  } else {
    const float band_limit = closest_distance + seed_band_;
    std::size_t best_count = 0;
    pcl::Indices best_members;
    int next_id = 0;
    for (const auto start : *eligible) {
      if (component[start] >= 0) continue;
      const int id = next_id++;
      grow(start, id, members);
      std::size_t in_band = 0;
      bool holds_closest = false;
      for (const auto j : members) {
        if (xy_distance(j) <= band_limit) ++in_band;
        holds_closest = holds_closest || j == closest;
      }
      // Strictly more wins; on a tie the component of the closest candidate wins.
      if (in_band > best_count || (in_band == best_count && holds_closest && in_band > 0)) {
        best_count = in_band;
        best_members.swap(members);
      }
    }
    region.indices = best_members;
  }
  std::sort(region.indices.begin(), region.indices.end());

  // The seed is the region's point closest to the robot (the closest candidate under kClosest).
  seed_ = closestToRobot(*input_, region.indices);
  this->deinitCompute();
}

template <typename PointT>
void SeededRegionGrowing<PointT>::extract(std::vector<pcl::PointIndices>& clusters) {
  clusters.clear();
  pcl::PointIndices region;
  segment(region);
  if (!region.indices.empty()) clusters.push_back(std::move(region));
}

}  // namespace pcl_greenseg
