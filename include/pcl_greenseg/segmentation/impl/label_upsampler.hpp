#pragma once

#include <algorithm>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <limits>
#include <stdexcept>
#include <string>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/features/impl/full_resolution_sphere_refinement.hpp"
#include "pcl_greenseg/filters/normal_consistency_filter.h"
#include "pcl_greenseg/segmentation/ground_plane_fitter.h"
#include "pcl_greenseg/segmentation/label_upsampler.h"

namespace pcl_greenseg {

namespace upsampler_detail {
/// Writes a normal past the caches where SSE2 can: a frame's normals (32 B a pixel, 10 MB
/// at 640x480) are written once and not read back by this frame, and a plain store would
/// first read every line it fills.
inline void storeNormal(pcl::Normal& to, const pcl::Normal& from) {
#if defined(__SSE2__)
  static_assert(sizeof(pcl::Normal) == 32 && alignof(pcl::Normal) >= 16);
  auto* out = reinterpret_cast<float*>(&to);
  const auto* in = reinterpret_cast<const float*>(&from);
  _mm_stream_ps(out, _mm_load_ps(in));
  _mm_stream_ps(out + 4, _mm_load_ps(in + 4));
#else
  to = from;
#endif
}
}  // namespace upsampler_detail

template <typename PointT>
void LabelUpsampler<PointT>::readSampleRow(const PointCloud& cloud,
                                           const std::vector<std::uint8_t>& valid,
                                           const BaseTest& base, int j) {
  if (j >= static_cast<int>(lattice_height_)) return;
  const std::size_t row = static_cast<std::size_t>(j) * decimation_ * cloud.width;
  std::uint8_t* flags = sample_is_ground_.data() + static_cast<std::size_t>(j) * lattice_width_;
  for (std::uint32_t i = 0; i < lattice_width_; ++i) {
    const std::size_t pixel = row + static_cast<std::size_t>(i) * decimation_;
    flags[i] =
        valid[pixel] != 0 && classifyBase(cloud[pixel].getVector3fMap(), base.plane, base.h_ground,
                                          base.robot_height, base.reference) == Label::kGround
            ? 1
            : 0;
  }
}

template <typename PointT>
std::int64_t LabelUpsampler<PointT>::nearestSample(const PointCloud& cloud,
                                                   const Eigen::Vector3f& point, int i0, int i1,
                                                   int j0, int j1) const {
  i0 = std::max(i0, 0);
  j0 = std::max(j0, 0);
  i1 = std::min(i1, static_cast<int>(lattice_width_) - 1);
  j1 = std::min(j1, static_cast<int>(lattice_height_) - 1);
  const auto S = static_cast<std::size_t>(decimation_);
  std::int64_t best = -1;
  float best_distance = std::numeric_limits<float>::infinity();
  for (int j = j0; j <= j1; ++j) {
    const std::size_t lattice_row = static_cast<std::size_t>(j) * lattice_width_;
    const std::size_t cloud_row = static_cast<std::size_t>(j) * S * cloud.width;
    for (int i = i0; i <= i1; ++i) {
      if (sample_is_ground_[lattice_row + i] == 0) continue;
      const float distance = (cloud[cloud_row + i * S].getVector3fMap() - point).squaredNorm();
      if (distance < best_distance) {  // the first of equals: deterministic
        best_distance = distance;
        best = static_cast<std::int64_t>(lattice_row + i);
      }
    }
  }
  return best;
}

template <typename PointT>
std::int64_t LabelUpsampler<PointT>::nearestInCell(const PointT* points, std::size_t width,
                                                   const Eigen::Vector3f& point, int i0, int i1,
                                                   int j0, int j1) const {
  // nearestSample's search over i0..i1 x j0..j1 (i1 <= i0 + 1, j1 <= j0 + 1, inside the
  // lattice), in its order, so that ties resolve the same way.
  const auto S = static_cast<std::size_t>(decimation_);
  std::int64_t best = -1;
  float best_distance = std::numeric_limits<float>::infinity();
  const auto consider = [&](int i, int j) {
    const std::size_t sample = static_cast<std::size_t>(j) * lattice_width_ + i;
    if (sample_is_ground_[sample] == 0) return;
    const float distance =
        (points[static_cast<std::size_t>(j) * S * width + i * S].getVector3fMap() - point)
            .squaredNorm();
    if (distance < best_distance) {
      best_distance = distance;
      best = static_cast<std::int64_t>(sample);
    }
  };
  consider(i0, j0);
  if (i1 != i0) consider(i1, j0);
  if (j1 != j0) {
    consider(i0, j1);
    if (i1 != i0) consider(i1, j1);
  }
  return best;
}

template <typename PointT>
void LabelUpsampler<PointT>::readCellChanges(const pcl::PointCloud<pcl::PointXYZL>& samples,
                                             int j) {
  const int j1 = std::min(j + 1, static_cast<int>(lattice_height_) - 1);
  const auto changes = [&](std::size_t sample) { return isChange(samples[sample].label); };
  const std::size_t row0 = static_cast<std::size_t>(j) * lattice_width_;
  const std::size_t row1 = static_cast<std::size_t>(j1) * lattice_width_;
  // A column's two samples, then each cell's pair of columns (clamped at the last).
  for (std::uint32_t i = 0; i < lattice_width_; ++i)
    cell_changes_[i] = changes(row0 + i) || changes(row1 + i) ? 1 : 0;
  for (std::uint32_t i = 0; i + 1 < lattice_width_; ++i) cell_changes_[i] |= cell_changes_[i + 1];
}

template <typename PointT>
bool LabelUpsampler<PointT>::changeWithin(const PointT* points, std::size_t width,
                                          const pcl::PointCloud<pcl::PointXYZL>& samples,
                                          const Eigen::Vector3f& point, int i0, int i1, int j0,
                                          int j1, float reach2) const {
  const auto S = static_cast<std::size_t>(decimation_);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const std::size_t sample = static_cast<std::size_t>(j) * lattice_width_ + i;
      if (!isChange(samples[sample].label)) continue;
      if ((points[static_cast<std::size_t>(j) * S * width + i * S].getVector3fMap() - point)
              .squaredNorm() < reach2)
        return true;
    }
  return false;
}

template <typename PointT>
Label LabelUpsampler<PointT>::boundaryVerdict(int u, int v, const Eigen::Vector3f& p,
                                              const GroundPlane& plane, pcl::Normal& normal,
                                              float& rho, std::uint32_t& count) const {
  int half_u = 0, half_v = 0;
  if (!boundary_.projection.window(p, boundary_.radius, half_u, half_v)) return Label::kGround;
  pcl::Normal own;
  const int per_half = boundary_.rows_per_half;
  const int row_step = per_half > 0 ? std::max(1, (half_v + per_half - 1) / per_half) : 1;
  const std::uint32_t own_count =
      boundary_.sphere->sphereAt(u, v, half_u, half_v, own, row_step, boundary_.column_step);
  normal = own;
  count = own_count;
  if (!std::isfinite(own.normal_x)) {  // too few neighbours: noise (Sec. 3.2.1)
    rho = std::numeric_limits<float>::quiet_NaN();
    return Label::kNoise;
  }
  rho = normalConsistency(own, plane.normal);  // Eq. 13
  const float kappa = own.curvature;
  if (rho >= boundary_.rho_min && kappa <= boundary_.kappa_max &&  // Eqs. 14, 16
      boundary_.raised.passes(rho, plane.signedDistance(p), kappa))
    return Label::kGround;
  return kappa > boundary_.kappa_noise ? Label::kNoise : Label::kObstacle;  // Eq. 20
}

template <typename PointT>
typename LabelUpsampler<PointT>::Counts LabelUpsampler<PointT>::transfer(
    PointCloud& cloud, const std::vector<std::uint8_t>& valid, const BaseTest& base,
    const GreenSegResult& lattice, pcl::PointCloud<pcl::Normal>& normals, std::vector<float>& rho,
    std::vector<std::uint32_t>& neighbours, pcl::Indices& obstacles) {
  if (decimation_ < 2) throw std::invalid_argument("LabelUpsampler: decimation must be >= 2");
  const int S = decimation_;
  lattice_width_ = latticeSize(cloud.width, S);
  lattice_height_ = latticeSize(cloud.height, S);
  const auto& samples = *lattice.cloud;
  if (cloud.height < 2 || cloud.size() != static_cast<std::size_t>(cloud.width) * cloud.height ||
      valid.size() != cloud.size() || samples.width != lattice_width_ ||
      samples.height != lattice_height_ ||
      samples.size() != static_cast<std::size_t>(lattice_width_) * lattice_height_ ||
      lattice.normals->size() != samples.size() || lattice.rho.size() != samples.size() ||
      lattice.neighbours.size() != samples.size())
    throw std::invalid_argument("LabelUpsampler: the lattice is not the " +
                                std::to_string(lattice_width_) + "x" +
                                std::to_string(lattice_height_) + " one of this cloud");
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  normals.resize(cloud.size());
  normals.width = cloud.width;
  normals.height = cloud.height;
  rho.resize(cloud.size());
  neighbours.resize(cloud.size());
  obstacles.clear();
  pcl::Normal none;
  none.normal_x = none.normal_y = none.normal_z = none.curvature = kNaN;
  const auto scale = static_cast<std::uint32_t>(S * S);
  const auto ground = toValue(Label::kGround), obstacle = toValue(Label::kObstacle);

  // The samples' Eq. 6, two lattice rows ahead of the row being transferred (the fallback's
  // square reaches that far), so that a sample row is classified while it is in cache.
  sample_is_ground_.resize(samples.size());
  readSampleRow(cloud, valid, base, 0);
  readSampleRow(cloud, valid, base, 1);
  Counts counts;
  pcl::Normal own;  // a pixel's own surface, when it decides on its own sphere
  // The arrays as plain pointers, held across the loop: through the result's shared
  // pointers and vectors the compiler reloaded them at every pixel (obstacles.push_back may
  // write anywhere, for all it knows).
  const pcl::Normal* const sample_normals = lattice.normals->data();
  const float* const sample_rho = lattice.rho.data();
  const std::uint32_t* const sample_neighbours = lattice.neighbours.data();
  const pcl::PointXYZL* const sample_points = samples.data();
  pcl::Normal* const normals_out = normals.data();
  float* const rho_out = rho.data();
  std::uint32_t* const neighbours_out = neighbours.data();
  PointT* const points = cloud.data();
  const std::uint8_t* const is_valid = valid.data();
  const std::size_t width = cloud.width;
  const int last_i = static_cast<int>(lattice_width_) - 1;
  const int last_j = static_cast<int>(lattice_height_) - 1;
  const bool boundary = boundary_.sphere != nullptr;
  const bool ring = boundary && boundary_.ring;
  const float reach2 = boundary_.reach * boundary_.reach;
  if (ring) state_.assign(cloud.size(), kOther);
  if (boundary) cell_changes_.resize(lattice_width_);
  // Eq. 6 on a local copy of the plane: through the pointer the compiler reloaded it at
  // every pixel, the output stores being able to alias it for all it knows.
  const GroundPlane plane = base.plane != nullptr ? *base.plane : GroundPlane();
  const GroundPlane* const base_plane = base.plane != nullptr ? &plane : nullptr;
  const float h_ground = base.h_ground, robot_height = base.robot_height;
  const HeightReference reference = base.reference;
  for (int v = 0; v < static_cast<int>(cloud.height); ++v) {
    const int j0 = v / S, j1 = v % S != 0 ? std::min(j0 + 1, last_j) : j0;
    if (v % S == 0) {
      readSampleRow(cloud, valid, base, j0 + 2);
      if (boundary) readCellChanges(samples, j0);
    }
    const std::size_t row = static_cast<std::size_t>(v) * width;
    // u / S and u % S kept by counting, not divided out at every pixel.
    int i0 = 0, phase = 0;
    for (int u = 0; u < static_cast<int>(width); ++u, ++phase) {
      if (phase == S) {
        phase = 0;
        ++i0;
      }
      const std::size_t index = row + static_cast<std::size_t>(u);
      auto& point = points[index];
      const Eigen::Vector3f p = point.getVector3fMap();
      const Label label = is_valid[index] == 0
                              ? Label::kUnknown
                              : classifyBase(p, base_plane, h_ground, robot_height, reference);
      std::int64_t k = -1;
      const int i1 = phase != 0 ? std::min(i0 + 1, last_i) : i0;
      if (label == Label::kGround) {
        ++counts.base_ground;
        k = nearestInCell(points, width, p, i0, i1, j0, j1);  // the sample itself, if one
        if (k < 0) k = nearestSample(cloud, p, i0 - 1, i1 + 1, j0 - 1, j1 + 1);
        if (k < 0) ++counts.orphans;
        if (k < 0 && ring) state_[index] = kRejected;
      } else if (label != Label::kUnknown) {
        point.label = toValue(label);
        if (label == Label::kObstacle) obstacles.push_back(static_cast<pcl::index_t>(index));
      }
      if (k < 0) {
        if (label == Label::kGround) {
          point.label = obstacle;
          obstacles.push_back(static_cast<pcl::index_t>(index));
        }
        upsampler_detail::storeNormal(normals_out[index], none);
        rho_out[index] = kNaN;
        neighbours_out[index] = 0;
        continue;
      }
      const auto sample = static_cast<std::size_t>(k);
      // The sample's normal goes straight to the output unless the pixel decides on its own.
      const pcl::Normal* normal = sample_normals + sample;
      float own_rho = sample_rho[sample];
      std::uint32_t count = sample_neighbours[sample] * scale;
      point.label = sample_points[sample].label;
      bool tested = false;
      if (boundary && point.label == ground && (phase != 0 || v % S != 0) &&
          cell_changes_[i0] != 0 &&
          (reach2 == 0.0F || changeWithin(points, width, samples, p, i0, std::min(i0 + 1, last_i),
                                          j0, std::min(j0 + 1, last_j), reach2))) {
        ++counts.boundary_tested;
        tested = true;
        own = *normal;
        point.label = toValue(boundaryVerdict(u, v, p, *base.plane, own, own_rho, count));
        normal = &own;
        if (point.label != ground) ++counts.boundary_rejected;
      }
      if (point.label == ground)
        ++counts.verified;
      else
        obstacles.push_back(static_cast<pcl::index_t>(index));  // rejected ground
      if (ring) {  // a sample has its own sphere (the lattice's): it keeps its label
        const bool is_sample = phase == 0 && v % S == 0;
        state_[index] = point.label != ground ? kRejected
                        : tested || is_sample ? kGroundTested
                                              : kGroundUntested;
      }
      upsampler_detail::storeNormal(normals_out[index], *normal);
      rho_out[index] = own_rho;
      neighbours_out[index] = count;
    }
  }
#if defined(__SSE2__)
  _mm_sfence();  // the streamed normals are visible before the result is handed on
#endif
  if (ring) testRing(cloud, plane, normals, rho, neighbours, obstacles, counts);
  return counts;
}

template <typename PointT>
void LabelUpsampler<PointT>::testRing(PointCloud& cloud, const GroundPlane& plane,
                                      pcl::PointCloud<pcl::Normal>& normals,
                                      std::vector<float>& rho,
                                      std::vector<std::uint32_t>& neighbours,
                                      pcl::Indices& obstacles, Counts& counts) {
  // Only the transfer's own rejections (kRejected) make a ring, not the ring's: a pixel's
  // verdict is its own sphere's, so the result does not depend on the scan's order. Spreading
  // on from the ring's rejections rejected the floor along every near-threshold chain (greenhouse
  // trials: mean IoU up to 0.017 below the exact path).
  const auto width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  const auto ground = toValue(Label::kGround);
  ring_rejected_.clear();
  pcl::Normal own;
  near_.resize(static_cast<std::size_t>(width) + 2);  // one pad byte each side
  ring_candidates_.resize(static_cast<std::size_t>(width));
  near_.front() = near_.back() = 0;
  for (int v = 0; v < height; ++v) {
    const std::uint8_t* above =
        state_.data() + static_cast<std::size_t>(std::max(v - 1, 0)) * width;
    const std::uint8_t* row = state_.data() + static_cast<std::size_t>(v) * width;
    const std::uint8_t* below =
        state_.data() + static_cast<std::size_t>(std::min(v + 1, height - 1)) * width;
    // Branch-free byte passes the compiler vectorizes: which columns of the three rows hold
    // rejected ground, then which pixels of this row are untested ground beside one. A
    // test only turns untested ground into tested ground, so neither pass sees it.
    std::uint8_t* near = near_.data() + 1;
    for (int u = 0; u < width; ++u)
      near[u] = static_cast<std::uint8_t>((above[u] == kRejected) | (row[u] == kRejected) |
                                          (below[u] == kRejected));
    std::uint8_t* candidate = ring_candidates_.data();
    for (int u = 0; u < width; ++u)
      candidate[u] = static_cast<std::uint8_t>((row[u] == kGroundUntested) &
                                               (near[u - 1] | near[u] | near[u + 1]));
    for (int u = 0; u < width; ++u) {
      // Candidates are rare: eight columns a load where none of them is one.
      if (u + 8 <= width) {
        std::uint64_t eight = 0;
        std::memcpy(&eight, candidate + u, sizeof(eight));
        if (eight == 0) {
          u += 7;
          continue;
        }
      }
      if (candidate[u] == 0) continue;
      const std::size_t index = static_cast<std::size_t>(v) * width + u;
      ++counts.boundary_tested;
      auto& point = cloud[index];
      own = normals[index];
      float own_rho = rho[index];
      std::uint32_t count = neighbours[index];
      point.label =
          toValue(boundaryVerdict(u, v, point.getVector3fMap(), plane, own, own_rho, count));
      normals[index] = own;
      rho[index] = own_rho;
      neighbours[index] = count;
      state_[index] = kGroundTested;  // a ring rejection is no kRejected: it makes no ring
      if (point.label == ground) continue;
      ++counts.boundary_rejected;
      --counts.verified;
      ring_rejected_.push_back(static_cast<pcl::index_t>(index));
    }
  }
  if (ring_rejected_.empty()) return;
  // P_obs^RG stays in index order: the ring's rejections (found in index order) merged in.
  merged_.resize(obstacles.size() + ring_rejected_.size());
  std::merge(obstacles.begin(), obstacles.end(), ring_rejected_.begin(), ring_rejected_.end(),
             merged_.begin());
  obstacles.assign(merged_.begin(), merged_.end());
}

}  // namespace pcl_greenseg
