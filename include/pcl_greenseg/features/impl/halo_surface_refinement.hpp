#pragma once

#include <algorithm>
#include <cmath>

#include "pcl_greenseg/features/halo_surface_refinement.h"
#include "pcl_greenseg/features/impl/surface_from_moments.hpp"
#include "pcl_greenseg/filters/normal_consistency_filter.h"

namespace pcl_greenseg {

template <typename PointT>
void HaloSurfaceRefinement<PointT>::setParameters(const GreenSegParameters& parameters) {
  tolerance_ = static_cast<float>(parameters.halo_tolerance);
  clearance_ = static_cast<float>(parameters.halo_clearance);
  r_ = static_cast<float>(parameters.r_neighbors);
  n_min_ = parameters.n_neighbors;
  rho_min_ = static_cast<float>(parameters.rho_min);
  kappa_max_ = static_cast<float>(parameters.kappa_max);
  r_g_ = static_cast<float>(parameters.r_growing);
  max_step_ = static_cast<float>(parameters.max_step);
  raised_ = RaisedRule::of(parameters);
}

template <typename PointT>
void HaloSurfaceRefinement<PointT>::add(Gathered& g, const PointT& p, const PointT& q,
                                        float delta_p) const {
  const Eigen::Vector3f d = q.getVector3fMap() - p.getVector3fMap();
  const float d2 = d.squaredNorm();
  if (!(d2 <= r_ * r_)) return;  // Eq. 10's sphere
  const float step = plane_.signedDistance(q.getVector3fMap()) - delta_p;
  if (std::abs(step) > tolerance_) {
    // Another surface: how close it comes to p_i along the plane.
    if (d2 - step * step < clearance_ * clearance_) g.clear = false;
    return;
  }
  double* m = g.moments;
  m[0] += 1.0;
  m[1] += d.x();
  m[2] += d.y();
  m[3] += d.z();
  m[4] += double(d.x()) * d.x();
  m[5] += double(d.x()) * d.y();
  m[6] += double(d.x()) * d.z();
  m[7] += double(d.y()) * d.y();
  m[8] += double(d.y()) * d.z();
  m[9] += double(d.z()) * d.z();
}

template <typename PointT>
void HaloSurfaceRefinement<PointT>::gatherOrganized(pcl::index_t i, Gathered& g) const {
  const auto& cloud = *input_;
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  const PointT& p = cloud[i];
  const float delta_p = plane_.signedDistance(p.getVector3fMap());
  int half_u = 0, half_v = 0;
  projection_->window(p.getVector3fMap(), r_, half_u, half_v);
  half_u = std::min(half_u, width);
  half_v = std::min(half_v, height);
  // About 17 x 17 samples whatever the depth: a plane patch's covariance needs far fewer,
  // and the cost per point stays bounded near the camera.
  constexpr int kSamplesPerHalf = 8;
  const int step = std::max(1, (std::max(half_u, half_v) + kSamplesPerHalf - 1) / kSamplesPerHalf);
  g.weight = double(step) * step;
  const int u = i % width, v = i / width;
  // Offsets are multiples of the step from p's own pixel, so the column through p (where a
  // wall stands right above its foot) is always sampled.
  for (int dv = -(half_v / step) * step; dv <= half_v; dv += step) {
    const int y = v + dv;
    if (y < 0 || y >= height) continue;
    for (int du = -(half_u / step) * step; du <= half_u; du += step) {
      const int x = u + du;
      if (x < 0 || x >= width) continue;
      const pcl::index_t j = static_cast<pcl::index_t>(y) * width + x;
      if (in_surface_[j]) add(g, p, cloud[j], delta_p);
    }
  }
}

template <typename PointT>
bool HaloSurfaceRefinement<PointT>::prepare() {
  const auto& cloud = *input_;
  if (!surface_) {
    PCL_ERROR("[pcl_greenseg::HaloSurfaceRefinement] needs the surface indices.\n");
    return false;
  }
  organized_ = projection_ && projection_->valid() && cloud.isOrganized();
  if (organized_) {
    in_surface_.assign(cloud.size(), 0);
    for (const auto j : *surface_) in_surface_[j] = 1;
  } else {
    if (!tree_) tree_.reset(new pcl::search::KdTree<PointT>(false));
    tree_->setInputCloud(input_, surface_);
  }
  return true;
}

template <typename PointT>
void HaloSurfaceRefinement<PointT>::compute(pcl::Indices& rescued) {
  rescued.clear();
  if (!(tolerance_ > 0.0F) || !this->initCompute()) return;
  if (!prepare()) {
    this->deinitCompute();
    return;
  }
  for (const auto i : *indices_) {
    Gathered g;
    if (organized_) {
      gatherOrganized(i, g);
    } else {
      const PointT& p = (*input_)[i];
      const float delta_p = plane_.signedDistance(p.getVector3fMap());
      tree_->radiusSearch(p, r_, found_, distances_);
      for (const auto j : found_) add(g, p, (*input_)[j], delta_p);
    }
    if (!g.clear || g.moments[0] * g.weight < n_min_) continue;
    pcl::Normal own;
    if (!surface_detail::surfaceOfMoments(g.moments, own)) continue;
    const float rho = normalConsistency(own, plane_.normal);
    const float delta = plane_.signedDistance((*input_)[i].getVector3fMap());
    if (rho >= rho_min_ && own.curvature <= kappa_max_ && raised_.passes(rho, delta, own.curvature))
      rescued.push_back(i);
  }
  this->deinitCompute();
}

template <typename PointT>
bool HaloSurfaceRefinement<PointT>::linked(pcl::index_t i, pcl::index_t j) const {
  const Eigen::Vector3f p = (*input_)[i].getVector3fMap(), q = (*input_)[j].getVector3fMap();
  if (!((p - q).squaredNorm() < r_g_ * r_g_)) return false;  // Eq. 18 (iii)
  return max_step_ <= 0.0F ||
         std::abs(plane_.signedDistance(p) - plane_.signedDistance(q)) <= max_step_;
}

template <typename PointT>
std::size_t HaloSurfaceRefinement<PointT>::attach(const pcl::Indices& rescued,
                                                  pcl::PointIndices& region) {
  if (rescued.empty() || region.indices.empty() || !(tolerance_ > 0.0F)) return 0;
  if (!this->initCompute()) return 0;
  if (!prepare()) {
    this->deinitCompute();
    return 0;
  }
  const auto& cloud = *input_;
  state_.assign(cloud.size(), 0);
  for (const auto i : rescued) state_[i] = 1;
  for (const auto i : region.indices) state_[i] = 2;
  // Chains start at the region: the rescued points next to it, then theirs, breadth first.
  // A chain stays within halo_tolerance of the delta of the region point it started from,
  // so that it cannot climb, link by link, the curved foot of a bowl.
  queue_.clear();
  origin_.resize(cloud.size());
  const auto delta = [&](pcl::index_t i) {
    return plane_.signedDistance(cloud[i].getVector3fMap());
  };
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  const auto visit = [&](pcl::index_t from, pcl::index_t j) {
    if (state_[j] != 1 || !linked(from, j) || !(std::abs(delta(j) - origin_[from]) <= tolerance_))
      return;
    state_[j] = 3;  // rescued and attached
    origin_[j] = origin_[from];
    queue_.push_back(j);
  };
  const auto neighbours = [&](pcl::index_t i) {
    if (organized_) {
      const int u = i % width, v = i / width;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int x = u + du, y = v + dv;
          if ((du || dv) && x >= 0 && y >= 0 && x < width && y < height) visit(i, y * width + x);
        }
    } else {
      tree_->radiusSearch(cloud[i], r_g_, found_, distances_);
      for (const auto j : found_) visit(i, j);
    }
  };
  // Seeds: rescued points with a region point among their neighbours (searched from the
  // rescued side, which is the smaller set).
  for (const auto r : rescued) {
    if (state_[r] != 1) continue;
    pcl::index_t touched = -1;  // the first region point it links to
    const float delta_r = delta(r);
    const auto touches = [&](pcl::index_t j) {
      return state_[j] == 2 && linked(r, j) && std::abs(delta_r - delta(j)) <= tolerance_;
    };
    if (organized_) {
      const int u = r % width, v = r / width;
      for (int dv = -1; dv <= 1 && touched < 0; ++dv)
        for (int du = -1; du <= 1 && touched < 0; ++du) {
          const int x = u + du, y = v + dv;
          if (x < 0 || y < 0 || x >= width || y >= height) continue;
          const pcl::index_t j = y * width + x;
          if (touches(j)) touched = j;
        }
    } else {
      tree_->radiusSearch(cloud[r], r_g_, found_, distances_);
      for (const auto j : found_)
        if (touched < 0 && touches(j)) touched = j;
    }
    if (touched >= 0) {
      state_[r] = 3;
      origin_[r] = delta(touched);
      queue_.push_back(r);
    }
  }
  for (std::size_t head = 0; head < queue_.size(); ++head) neighbours(queue_[head]);
  const std::size_t attached = queue_.size();
  region.indices.insert(region.indices.end(), queue_.begin(), queue_.end());
  std::sort(region.indices.begin(), region.indices.end());
  this->deinitCompute();
  return attached;
}

}  // namespace pcl_greenseg
