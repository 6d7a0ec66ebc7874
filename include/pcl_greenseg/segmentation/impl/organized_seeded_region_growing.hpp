#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "pcl_greenseg/features/impl/organized_local_surface_estimation.hpp"
#include "pcl_greenseg/filters/normal_consistency_filter.h"
#include "pcl_greenseg/segmentation/organized_seeded_region_growing.h"
#include "pcl_greenseg/segmentation/seeded_region_growing.h"

namespace pcl_greenseg {

template <typename PointT>
void OrganizedSeededRegionGrowing<PointT>::setParameters(const GreenSegParameters& parameters) {
  h_ground_ = static_cast<float>(parameters.max_surface_height);
  rho_min_ = static_cast<float>(parameters.rho_min);
  r_g_ = static_cast<float>(parameters.r_growing);
  max_step_ = static_cast<float>(parameters.max_step);
  seed_rule_ = parameters.seed_rule;
  seed_band_ = static_cast<float>(parameters.seed_band);
  components_.setParameters(parameters);
  gap_height_ = static_cast<float>(parameters.gap_height);
}

template <typename PointT>
bool OrganizedSeededRegionGrowing<PointT>::crossesRaisedSurface(pcl::index_t i,
                                                                pcl::index_t j) const {
  const auto& cloud = *input_;
  const int width = static_cast<int>(cloud.width);
  const int u0 = i % width, v0 = i / width, u1 = j % width, v1 = j / width;
  const float limit = std::max(delta_[i], delta_[j]) + gap_height_;
  // The pixels strictly between, one per step along the longer axis.
  const int steps = std::max(std::abs(u1 - u0), std::abs(v1 - v0));
  for (int k = 1; k < steps; ++k) {
    const int u = u0 + static_cast<int>(std::lround(double(u1 - u0) * k / steps));
    const int v = v0 + static_cast<int>(std::lround(double(v1 - v0) * k / steps));
    const Eigen::Vector3f q = cloud[static_cast<std::size_t>(v) * width + u].getVector3fMap();
    if (q.allFinite() && plane_.signedDistance(q) > limit) return true;
  }
  return false;
}

template <typename PointT>
bool OrganizedSeededRegionGrowing<PointT>::chainedAtFullResolution(pcl::index_t i,
                                                                   pcl::index_t j) const {
  const auto& full = *full_cloud_;
  const int width = static_cast<int>(input_->width), full_width = static_cast<int>(full.width);
  const int S = decimation_;
  const int du = j % width - i % width, dv = j / width - i / width;
  const float r2 = r_g_ * r_g_;
  const int u = (i % width) * S, v = (i / width) * S;
  Eigen::Vector3f previous = (*input_)[i].getVector3fMap();
  for (int k = 1; k < S; ++k) {  // lattice pixel (u, v) is full-resolution pixel (S u, S v)
    const auto m = static_cast<std::size_t>(v + k * dv) * full_width + (u + k * du);
    if ((*full_valid_)[m] == 0) return false;
    const Eigen::Vector3f q = full[m].getVector3fMap();
    if (!(organized_detail::squaredDistance(q, previous) < r2) ||
        !(std::abs(plane_.signedDistance(q)) <= h_ground_))
      return false;
    previous = q;
  }
  return organized_detail::squaredDistance((*input_)[j].getVector3fMap(), previous) < r2;
}

template <typename PointT>
pcl::index_t OrganizedSeededRegionGrowing<PointT>::find(pcl::index_t i) {
  while (parent_[i] != i) {
    parent_[i] = parent_[parent_[i]];  // path halving
    i = parent_[i];
  }
  return i;
}

template <typename PointT>
void OrganizedSeededRegionGrowing<PointT>::join(pcl::index_t a, pcl::index_t b) {
  a = find(a);
  b = find(b);
  if (a == b) return;
  // The lower index becomes the root: roots do not depend on the order of the joins.
  if (a < b)
    parent_[b] = a;
  else
    parent_[a] = b;
}

template <typename PointT>
void OrganizedSeededRegionGrowing<PointT>::linkGridNeighbours() {
  const auto& cloud = *input_;
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  const float r2 = r_g_ * r_g_;
  // Each pair of 8-neighbours is tested once, from its first pixel in raster order: joined
  // when within r_g (Eq. 18 iii) and the step limit, else both pixels are borders. A pixel
  // next to a hole or a non-candidate is a border too (the image's edge is not): the
  // eligibility mask framed by one pixel of kOutside makes that nine loads, no bounds tests.
  // The partition and the borders do not depend on the order the pairs are visited in.
  constexpr std::uint8_t kOutside = 2;  // beyond the image: not a hole, not a neighbour
  const int framed_width = width + 2;
  framed_.assign(static_cast<std::size_t>(framed_width) * (height + 2), kOutside);
  for (int v = 0; v < height; ++v)
    std::copy_n(eligible_.data() + static_cast<std::size_t>(v) * width, width,
                framed_.data() + static_cast<std::size_t>(v + 1) * framed_width + 1);
  for (const auto i : members_) border_[i] = 0;
  const int fw = framed_width;
  // (du, dv) of the forward neighbours, and their offsets in the frame and in the cloud.
  const int forward_framed[4] = {1, fw - 1, fw, fw + 1};
  const int forward_cloud[4] = {1, width - 1, width, width + 1};
  for (int v = 0; v < height; ++v) {
    const std::uint8_t* row = framed_.data() + static_cast<std::size_t>(v + 1) * fw + 1;
    for (int u = 0; u < width; ++u) {
      const std::uint8_t* at = row + u;
      if (*at != 1) continue;
      const pcl::index_t i = static_cast<pcl::index_t>(v) * width + u;
      bool border = (at[-fw - 1] == 0) | (at[-fw] == 0) | (at[-fw + 1] == 0) | (at[-1] == 0) |
                    (at[1] == 0) | (at[fw - 1] == 0) | (at[fw] == 0) | (at[fw + 1] == 0);
      const Eigen::Vector3f p = cloud[i].getVector3fMap();
      // join(i, j) with i's root found once: a root stays a root until it is linked, and
      // linking the larger root under the smaller leaves the same roots in any order.
      pcl::index_t root_i = -1;
      for (int k = 0; k < 4; ++k) {
        if (at[forward_framed[k]] != 1) continue;
        const pcl::index_t j = i + forward_cloud[k];
        const bool linked = organized_detail::squaredDistance(cloud[j].getVector3fMap(), p) < r2 ||
                            (full_cloud_ != nullptr && chainedAtFullResolution(i, j));
        if (linked && stepAllowed(i, j)) {
          if (root_i < 0) root_i = find(i);
          const pcl::index_t root_j = find(j);
          if (root_j < root_i) {
            parent_[root_i] = root_j;
            root_i = root_j;
          } else if (root_i < root_j) {
            parent_[root_j] = root_i;
          }
        } else {
          border = true;
          border_[j] = 1;
        }
      }
      if (border) border_[i] = 1;
    }
  }
}

template <typename PointT>
void OrganizedSeededRegionGrowing<PointT>::linkAcrossGaps() {
  const auto& cloud = *input_;
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  const float r2 = r_g_ * r_g_;
  // A link across a gap joins two borders: on a locally flat surface the border of the far
  // component lies between p and any of its points within r_g, so it is nearer still. Border
  // pixels listed per image row (sorted by column) make each window a few binary searches.
  row_start_.assign(static_cast<std::size_t>(height) + 1, 0);
  border_columns_.clear();
  for (int v = 0; v < height; ++v) {
    const std::uint8_t* row = border_.data() + static_cast<std::size_t>(v) * width;
    for (int u = 0; u < width; ++u)
      if (row[u] && eligible_[static_cast<std::size_t>(v) * width + u])
        border_columns_.push_back(u);
    row_start_[v + 1] = static_cast<pcl::index_t>(border_columns_.size());
  }
  border_count_ = border_columns_.size();
  // next_border_[v width + u]: the row's first entry at column u or beyond (its end when
  // none), filled span by span between consecutive entries.
  next_border_.resize(static_cast<std::size_t>(width) * height);
  for (int v = 0; v < height; ++v) {
    pcl::index_t* next = next_border_.data() + static_cast<std::size_t>(v) * width;
    const pcl::index_t last = row_start_[v + 1];
    int u = 0;
    for (pcl::index_t k = row_start_[v]; k < last; ++k) {
      const int column = border_columns_[k];
      std::fill(next + u, next + column + 1, k);
      u = column + 1;
    }
    std::fill(next + u, next + width, last);
  }
  // Runs of consecutive border entries of a row that share a grid component: a run whose
  // component is already i's cannot join anything, so it is skipped whole (noisy ground is
  // nearly all border, and nearly all of it one component).
  run_root_.resize(border_count_);
  run_end_.resize(border_count_);
  for (int v = 0; v < height; ++v) {
    const pcl::index_t first = row_start_[v], last = row_start_[v + 1];
    for (pcl::index_t k = first; k < last; ++k)
      run_root_[k] = find(static_cast<pcl::index_t>(v) * width + border_columns_[k]);
    for (pcl::index_t k = last - 1; k >= first; --k)
      run_end_[k] = (k + 1 < last && run_root_[k + 1] == run_root_[k]) ? run_end_[k + 1] : k + 1;
  }
  // The border pixels search row by row, in groups of up to kGroup consecutive entries of
  // one component: a window row whose entries within the group's widest reach all belong
  // to that component holds nothing any of them can join, and is passed over once for
  // the whole group. Only pairs already in one component are skipped, so the partition
  // (and the roots, each component's lowest index) is that of searching pair by pair.
  constexpr int kGroup = 16;
  struct Searcher {
    pcl::index_t i;
    int u, u0, u1, v1;
  };
  std::array<Searcher, kGroup> group;
  for (int v = 0; v < height; ++v) {
    const pcl::index_t row_end = row_start_[v + 1];
    for (pcl::index_t g = row_start_[v]; g < row_end;) {
      pcl::index_t root = find(run_root_[g]);
      int size = 0, reach_u0 = width, reach_u1 = -1, reach_v1 = v;
      for (; g < row_end && size < kGroup && find(run_root_[g]) == root; ++g) {
        const int u = border_columns_[g];
        const pcl::index_t i = static_cast<pcl::index_t>(v) * width + u;
        int half_u = 0, half_v = 0;
        projection_.window(cloud[i].getVector3fMap(), r_g_, half_u, half_v);
        Searcher& q = group[size++];
        q = {i, u, std::max(0, u - std::min(half_u, width)), std::min(width - 1, u + half_u),
             std::min(height - 1, v + half_v)};
        reach_u0 = std::min(reach_u0, q.u0);
        reach_u1 = std::max(reach_u1, q.u1);
        reach_v1 = std::max(reach_v1, q.v1);
      }
      // Each pair once, from its first pixel in raster order: the windows are conservative,
      // so j within r_g of p_i lies in i's window and i in j's.
      for (int y = v; y <= reach_v1; ++y) {
        const pcl::index_t last = row_start_[y + 1];
        const int from = y == v ? group[0].u + 1 : reach_u0;
        pcl::index_t k =
            from < width ? next_border_[static_cast<std::size_t>(y) * width + from] : last;
        while (k < last && border_columns_[k] <= reach_u1 && find(run_root_[k]) == root)
          k = run_end_[k];
        if (k >= last || border_columns_[k] > reach_u1) continue;
        // Everything before the first entry of another component is the group's, joins or not.
        const pcl::index_t foreign = k;
        for (int s = 0; s < size; ++s) {
          const Searcher& q = group[s];
          if (y > q.v1) continue;
          const Eigen::Vector3f p = cloud[q.i].getVector3fMap();
          const int start = y == v ? q.u + 1 : q.u0;
          k = start < width ? next_border_[static_cast<std::size_t>(y) * width + start] : last;
          k = std::max(k, foreign);
          while (k < last && border_columns_[k] <= q.u1) {
            if (find(run_root_[k]) == root) {
              k = run_end_[k];
              continue;
            }
            const pcl::index_t j = y * width + border_columns_[k];
            if (organized_detail::squaredDistance(cloud[j].getVector3fMap(), p) < r2 &&
                stepAllowed(q.i, j) &&
                (gap_height_ <= 0.0F || !crossesRaisedSurface(q.i, j) ||
                 !crossesRaisedSurface(j, q.i))) {
              join(q.i, j);
              root = find(q.i);
            }
            ++k;
          }
        }
      }
    }
  }
}

template <typename PointT>
pcl::index_t OrganizedSeededRegionGrowing<PointT>::chooseRoot(pcl::index_t closest,
                                                              float closest_distance) {
  if (seed_rule_ == SeedRule::kClosest) return find(closest);
  // SeededRegionGrowing visits components in the order of their first candidate (in index
  // order) and keeps the first with most candidates in the band, unless a later one with as
  // many holds the closest candidate.
  // The parents are flat here (segment): a member's root is its parent.
  const float band_limit = closest_distance + seed_band_;
  for (const auto i : members_) in_band_[parent_[i]] = 0;
  for (std::size_t k = 0; k < members_.size(); ++k)
    if (member_distance_[k] <= band_limit) ++in_band_[parent_[members_[k]]];
  const pcl::index_t closest_root = parent_[closest];
  pcl::index_t best = -1;
  std::uint32_t best_count = 0;
  for (const auto i : members_) {
    const pcl::index_t root = parent_[i];
    // Read once, at the component's first candidate; a component with nothing left to
    // count cannot win, so later candidates of it change nothing.
    const std::uint32_t count = in_band_[root];
    in_band_[root] = 0;
    if (count > best_count || (count == best_count && root == closest_root && count > 0)) {
      best = root;
      best_count = count;
    }
  }
  return best;
}

template <typename PointT>
void OrganizedSeededRegionGrowing<PointT>::segment(pcl::PointIndices& region) {
  region.indices.clear();
  seed_ = -1;
  border_count_ = 0;
  if (!this->initCompute()) return;
  region.header = input_->header;
  const auto& cloud = *input_;
  const std::size_t n = cloud.size();
  if (cloud.height <= 1 || static_cast<std::size_t>(cloud.width) * cloud.height != n ||
      !projection_.valid()) {
    PCL_ERROR(
        "[pcl_greenseg::OrganizedSeededRegionGrowing] needs an organized cloud and its "
        "projection.\n");
    this->deinitCompute();
    return;
  }
  if (normals_ && normals_->size() != n) {
    PCL_ERROR("[pcl_greenseg::OrganizedSeededRegionGrowing] needs one normal per input point.\n");
    this->deinitCompute();
    return;
  }

  // Conditions (i) and (ii) of Eq. 18, as SeededRegionGrowing tests them.
  eligible_.assign(n, 0);
  border_.resize(n);
  parent_.resize(n);
  delta_.resize(n);
  in_band_.resize(n);
  members_.clear();
  member_distance_.clear();
  members_sorted_ = true;
  // Eq. 17 on the way; the strict comparison keeps the first of equally close candidates.
  pcl::index_t closest = -1;
  float closest_distance = 0.0F;
  for (const auto i : *indices_) {
    const Eigen::Vector3f p = cloud[i].getVector3fMap();
    const float delta = plane_.signedDistance(p);
    if (!p.allFinite() || std::abs(delta) > h_ground_) continue;
    if (normals_ && !(normalConsistency((*normals_)[i], plane_.normal) >= rho_min_)) continue;
    if (eligible_[i]) continue;  // a repeated index
    eligible_[i] = 1;
    delta_[i] = delta;
    parent_[i] = i;
    members_sorted_ = members_sorted_ && (members_.empty() || i > members_.back());
    members_.push_back(i);
    const float distance = distanceToRobot(cloud[i]);
    member_distance_.push_back(distance);
    if (closest < 0 || distance < closest_distance) {
      closest = i;
      closest_distance = distance;
    }
  }
  if (members_.empty()) {
    this->deinitCompute();
    return;
  }

  linkGridNeighbours();
  linkAcrossGaps();
  // Every member straight under its root: the reads below take one load, not a walk.
  for (const auto i : members_) parent_[i] = find(i);
  if (components_.enabled()) {
    components_.setAreasKnown(projection_.valid());
    components_.reset(n);
    for (const auto i : members_) {
      const double size = components_.byArea()
                              ? projection_.pixelFootprint(cloud[i].getVector3fMap(), plane_.normal)
                              : 1.0;
      components_.add(static_cast<std::size_t>(find(i)), delta_[i], size);
    }
    components_.finish();
    bool any = false;
    for (const auto i : members_) any = any || components_.accepted(find(i));
    if (any) {
      for (std::size_t i = 0; i < n; ++i)
        if (eligible_[i] && components_.accepted(find(static_cast<pcl::index_t>(i))))
          region.indices.push_back(static_cast<pcl::index_t>(i));
      seed_ = closestToRobot(cloud, region.indices);
      this->deinitCompute();
      return;
    }
  }
  const pcl::index_t root = chooseRoot(closest, closest_distance);
  if (root >= 0 && members_sorted_) {
    // In index order already; the seed is the first closest of them (Eq. 17 again).
    float seed_distance = 0.0F;
    for (std::size_t k = 0; k < members_.size(); ++k) {
      const pcl::index_t i = members_[k];
      if (parent_[i] != root) continue;
      if (seed_ < 0 || member_distance_[k] < seed_distance) {
        seed_ = i;
        seed_distance = member_distance_[k];
      }
      region.indices.push_back(i);
    }
  } else if (root >= 0) {
    for (std::size_t i = 0; i < n; ++i)
      if (eligible_[i] && parent_[i] == root)
        region.indices.push_back(static_cast<pcl::index_t>(i));
    seed_ = closestToRobot(cloud, region.indices);
  }
  this->deinitCompute();
}

template <typename PointT>
void OrganizedSeededRegionGrowing<PointT>::extract(std::vector<pcl::PointIndices>& clusters) {
  clusters.clear();
  pcl::PointIndices region;
  segment(region);
  if (!region.indices.empty()) clusters.push_back(std::move(region));
}

}  // namespace pcl_greenseg
