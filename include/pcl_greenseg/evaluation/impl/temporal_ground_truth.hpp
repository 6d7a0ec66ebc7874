#pragma once

#include <algorithm>
#include <cmath>

#include <pcl/common/point_tests.h>

#include "pcl_greenseg/evaluation/temporal_ground_truth.h"

namespace pcl_greenseg {

namespace detail {

/// A key holds 21 bits per axis: +-2^20 voxels, +-52 km at 5 cm.
constexpr std::int64_t kVoxelKeyOffset = std::int64_t{1} << 20;

/// Packed keys use 63 bits: this one is never a voxel.
constexpr std::uint64_t kNoKey = ~std::uint64_t{0};
/// Entries of the direct-mapped voxel caches (a power of two).
constexpr std::size_t kVoxelCacheSize = 4096;

/// Within-frame tie order: a voxel split evenly between ground and anything else must not
/// vote drivable.
constexpr std::uint32_t kTieOrder[kNumLabels - 1] = {toValue(Label::kObstacle),
                                                     toValue(Label::kAbove), toValue(Label::kNoise),
                                                     toValue(Label::kGround)};

}  // namespace detail

template <typename PointT>
std::size_t TemporalGroundTruth<PointT>::KeyHash::operator()(std::uint64_t key) const {
  // splitmix64 finaliser: packed neighbouring keys differ in few low bits.
  key ^= key >> 30;
  key *= 0xbf58476d1ce4e5b9ULL;
  key ^= key >> 27;
  key *= 0x94d049bb133111ebULL;
  key ^= key >> 31;
  return static_cast<std::size_t>(key);
}

template <typename PointT>
void TemporalGroundTruth<PointT>::setVoxelSize(double voxel_size) {
  if (voxel_size != voxel_size_) clear();
  voxel_size_ = voxel_size;
}

template <typename PointT>
void TemporalGroundTruth<PointT>::clear() {
  frames_.clear();
  votes_.clear();
  cached_first_ = cached_last_ = 0;
}

template <typename PointT>
bool TemporalGroundTruth<PointT>::voxelKey(const Eigen::Vector3d& p_world,
                                           std::uint64_t& key) const {
  // A product, not a division: the same cell up to an ulp at a voxel face, and it is the
  // cost of every point.
  const double inverse = 1.0 / voxel_size_;
  std::uint64_t packed = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const double cell = std::floor(p_world[axis] * inverse);
    if (!(cell >= -detail::kVoxelKeyOffset && cell < detail::kVoxelKeyOffset)) return false;
    packed = (packed << 21) |
             static_cast<std::uint64_t>(static_cast<std::int64_t>(cell) + detail::kVoxelKeyOffset);
  }
  key = packed;
  return true;
}

template <typename PointT>
bool TemporalGroundTruth<PointT>::addFrame(const PointCloud& cloud,
                                           const Eigen::Isometry3d& world_T_base) {
  if (!(voxel_size_ > 0.0) || !std::isfinite(voxel_size_)) {
    PCL_ERROR("[pcl_greenseg::TemporalGroundTruth::addFrame] voxel size %g is not > 0\n",
              voxel_size_);
    return false;
  }
  if (!world_T_base.matrix().allFinite()) {
    PCL_ERROR("[pcl_greenseg::TemporalGroundTruth::addFrame] the pose is not finite\n");
    return false;
  }
  std::unordered_map<std::uint64_t, VoteCounts, KeyHash> frame;
  frame.reserve(cloud.size() / 16 + 16);
  // Points of one voxel come in runs along image rows and recur on the next rows: a small
  // direct-mapped cache in front of the map saves most lookups (map nodes never move).
  std::vector<std::pair<std::uint64_t, VoteCounts*>> cache(detail::kVoxelCacheSize,
                                                           {detail::kNoKey, nullptr});
  const KeyHash hash;
  for (const PointT& point : cloud) {
    if (point.label == 0 || !pcl::isFinite(point)) continue;
    if (point.label >= kNumLabels) {
      PCL_ERROR("[pcl_greenseg::TemporalGroundTruth::addFrame] label %u is not a greenseg label\n",
                point.label);
      return false;
    }
    std::uint64_t key = 0;
    if (!voxelKey(world_T_base * point.getVector3fMap().template cast<double>(), key)) {
      PCL_ERROR("[pcl_greenseg::TemporalGroundTruth::addFrame] a point is too far out\n");
      return false;
    }
    auto& slot = cache[hash(key) & (detail::kVoxelCacheSize - 1)];
    if (slot.first != key) slot = {key, &frame[key]};  // value-initialised: all counts 0
    ++(*slot.second)[point.label];
  }
  FrameVotes votes;
  votes.world_T_base = world_T_base;
  votes.keys.reserve(frame.size());
  votes.labels.reserve(frame.size());
  for (const auto& [key, counts] : frame) {
    std::uint32_t majority = detail::kTieOrder[0];
    for (std::uint32_t label : detail::kTieOrder) {
      if (counts[label] > counts[majority]) majority = label;
    }
    votes.keys.push_back(key);
    votes.labels.push_back(static_cast<std::uint8_t>(majority));
  }
  frames_.push_back(std::move(votes));
  return true;
}

template <typename PointT>
std::pair<std::size_t, std::size_t> TemporalGroundTruth<PointT>::windowOf(
    std::size_t t, std::size_t frames) const {
  const std::size_t half = window_ / 2;
  std::size_t first = t >= half ? t - half : 0;
  if (edges_ == WindowEdges::kClip) return {first, std::min(frames, t + (window_ - half))};
  if (frames <= window_) return {0, frames};
  first = std::min(first, frames - window_);
  return {first, first + window_};
}

template <typename PointT>
void TemporalGroundTruth<PointT>::addVotes(const FrameVotes& frame) {
  for (std::size_t i = 0; i < frame.keys.size(); ++i) ++votes_[frame.keys[i]][frame.labels[i]];
}

template <typename PointT>
void TemporalGroundTruth<PointT>::removeVotes(const FrameVotes& frame) {
  for (std::size_t i = 0; i < frame.keys.size(); ++i) {
    const auto found = votes_.find(frame.keys[i]);
    VoteCounts& counts = found->second;
    --counts[frame.labels[i]];
    // Erasing empty voxels keeps the map to the window's voxels: memory stays bounded.
    bool empty = true;
    for (std::uint32_t count : counts) empty = empty && count == 0;
    if (empty) votes_.erase(found);
  }
}

template <typename PointT>
void TemporalGroundTruth<PointT>::slideTo(std::size_t first, std::size_t last) {
  if (first >= cached_last_ || last <= cached_first_) {
    votes_.clear();
    for (std::size_t f = first; f < last; ++f) addVotes(frames_[f]);
  } else {
    for (std::size_t f = cached_first_; f < first; ++f) removeVotes(frames_[f]);
    for (std::size_t f = last; f < cached_last_; ++f) removeVotes(frames_[f]);
    for (std::size_t f = first; f < cached_first_; ++f) addVotes(frames_[f]);
    for (std::size_t f = cached_last_; f < last; ++f) addVotes(frames_[f]);
  }
  cached_first_ = first;
  cached_last_ = last;
}

template <typename PointT>
std::uint32_t TemporalGroundTruth<PointT>::accepted(const VoteCounts& counts,
                                                    std::size_t window_frames) const {
  std::uint32_t best = 0, observed = 0;
  bool unique = false;
  for (std::uint32_t label = 1; label < kNumLabels; ++label) {
    observed += counts[label];
    if (counts[label] > counts[best]) {
      best = label;
      unique = true;
    } else if (best != 0 && counts[label] == counts[best]) {
      unique = false;
    }
  }
  if (best == 0 || !unique) return 0;
  const double n =
      static_cast<double>(denominator_ == PsiDenominator::kWindow ? window_frames : observed);
  // The small slack keeps 0.9 * 10 at 9 votes, whatever the rounding of 0.9.
  const double required = std::max(1.0, std::ceil(psi_min_ * n - 1e-9));
  return counts[best] >= required ? best : 0;
}

template <typename PointT>
bool TemporalGroundTruth<PointT>::compute(std::size_t t, PointCloud& output) {
  const char* const name = "[pcl_greenseg::TemporalGroundTruth::compute]";
  if (window_ < 1 || !(psi_min_ > 0.0 && psi_min_ <= 1.0)) {
    PCL_ERROR("%s window %zu must be >= 1 and psi_min %g in (0, 1]\n", name, window_, psi_min_);
    return false;
  }
  const std::size_t frames = sequence_length_ != 0 ? sequence_length_ : frames_.size();
  const auto [first, last] = windowOf(t, frames);
  if (t >= frames || t >= frames_.size() || last > frames_.size()) {
    PCL_ERROR("%s frame %zu or the end of its window (%zu) has not been added (%zu frames)\n", name,
              t, last, frames_.size());
    return false;
  }
  if (!this->initCompute()) return false;
  slideTo(first, last);

  const Eigen::Isometry3d& world_T_base = frames_[t].world_T_base;
  output = *input_;
  for (PointT& point : output) point.label = 0;
  TruthCoverage coverage;
  coverage.window_first = first;
  coverage.window_last = last;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> cache(detail::kVoxelCacheSize,
                                                             {detail::kNoKey, 0});
  const KeyHash hash;
  for (const pcl::index_t index : *indices_) {
    const PointT& point = (*input_)[index];
    if (!pcl::isFinite(point)) continue;
    const bool labelled = point.label != 0;
    if (labelled) ++coverage.labelled;
    if (!labelled && !label_unlabelled_) continue;
    std::uint64_t key = 0;
    if (!voxelKey(world_T_base * point.getVector3fMap().template cast<double>(), key)) continue;
    auto& slot = cache[hash(key) & (detail::kVoxelCacheSize - 1)];
    if (slot.first != key) {
      const auto found = votes_.find(key);
      slot = {key, found == votes_.end() ? 0 : accepted(found->second, last - first)};
    }
    output[index].label = slot.second;
    if (slot.second != 0 && labelled) ++coverage.defined;
  }
  for (const PointT& point : output) ++coverage.truth[point.label];
  coverage_ = coverage;
  this->deinitCompute();
  return true;
}

}  // namespace pcl_greenseg
