#pragma once

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <Eigen/Eigenvalues>

#include "pcl_greenseg/organized_local_surface_estimation.h"

namespace pcl_greenseg {

namespace organized_detail {

// Exact n S_ab - S_a S_b of 64-bit sums (GCC and Clang; __extension__ keeps -Wpedantic quiet).
__extension__ typedef __int128 Int128;

/// Squared distance exactly as FLANN's L2 accumulates it for 3-D points (left to right,
/// in float): the exact pass must draw the kd-tree's sphere boundary bit for bit.
inline float squaredDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const float dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
  float result = 0.0F;
  result += dx * dx;
  result += dy * dy;
  result += dz * dz;
  return result;
}

// Four lanes of GCC/Clang vector extensions: SSE2 on x86-64, NEON on ARM, no intrinsics.
typedef float Float4 __attribute__((vector_size(16)));
typedef int Int4 __attribute__((vector_size(16)));

/// Moments about p of the pixels of one image row inside the sphere: the sphere test as
/// FLANN draws it (d^2 < r^2, summed left to right in float), weight 0 or 1 without a
/// branch, four independent lanes (no float sum is reassociated). Adds into `acc` (lanes)
/// and `tail` (the row's last count % 4 pixels); reduceMoments() empties them into doubles.
struct RowMoments {
  Float4 acc[10] = {};
  float tail[10] = {};
};

inline void accumulateRow(const float* xs, const float* ys, const float* zs, int count,
                          const Eigen::Vector3f& p, float r2, RowMoments& m) {
  const Float4 px = {p.x(), p.x(), p.x(), p.x()}, py = {p.y(), p.y(), p.y(), p.y()},
               pz = {p.z(), p.z(), p.z(), p.z()}, radius2 = {r2, r2, r2, r2};
  const Int4 one_bits = {0x3f800000, 0x3f800000, 0x3f800000, 0x3f800000};  // 1.0F
  Float4* acc = m.acc;
  int x = 0;
  for (; x + 4 <= count; x += 4) {
    Float4 qx, qy, qz;
    std::memcpy(&qx, xs + x, sizeof(qx));
    std::memcpy(&qy, ys + x, sizeof(qy));
    std::memcpy(&qz, zs + x, sizeof(qz));
    const Float4 dx = qx - px, dy = qy - py, dz = qz - pz;
    Float4 d2 = dx * dx;
    d2 = d2 + dy * dy;
    d2 = d2 + dz * dz;
    const Int4 inside = d2 < radius2;
    const Int4 w_bits = inside & one_bits;
    Float4 w;
    std::memcpy(&w, &w_bits, sizeof(w));
    const Float4 wx = w * dx, wy = w * dy, wz = w * dz;
    acc[0] += w, acc[1] += wx, acc[2] += wy, acc[3] += wz;
    acc[4] += wx * dx, acc[5] += wx * dy, acc[6] += wx * dz;
    acc[7] += wy * dy, acc[8] += wy * dz, acc[9] += wz * dz;
  }
  float* tail = m.tail;
  for (; x < count; ++x) {
    const float dx = xs[x] - p.x(), dy = ys[x] - p.y(), dz = zs[x] - p.z();
    float d2 = dx * dx;
    d2 += dy * dy;
    d2 += dz * dz;
    if (!(d2 < r2)) continue;
    tail[0] += 1.0F, tail[1] += dx, tail[2] += dy, tail[3] += dz;
    tail[4] += dx * dx, tail[5] += dx * dy, tail[6] += dx * dz;
    tail[7] += dy * dy, tail[8] += dy * dz, tail[9] += dz * dz;
  }
}

/// Adds the lanes to `sums` in double and clears them (a tile's worth at a time: float
/// sums stay short).
inline void reduceMoments(RowMoments& m, double* sums) {
  for (int c = 0; c < 10; ++c)
    sums[c] +=
        static_cast<double>(m.acc[c][0]) + m.acc[c][1] + m.acc[c][2] + m.acc[c][3] + m.tail[c];
  m = RowMoments();
}

/// Normal and kappa from a covariance, with LocalSurfaceEstimation's acceptance rule.
/// False when the neighbourhood has no unique normal.
template <typename Scalar>
bool surfaceFromCovariance(const Eigen::Matrix<Scalar, 3, 3>& covariance, pcl::Normal& out,
                           bool closed_form = false) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Scalar, 3, 3>> solver;
  if (closed_form)
    solver.computeDirect(covariance);
  else
    solver.compute(covariance);
  if (solver.info() != Eigen::Success) return false;
  const auto lambda = solver.eigenvalues();  // ascending
  const Scalar trace = lambda.sum();
  if (!(lambda(1) > Scalar(1e-12) * std::max(Scalar(1e-12), lambda(2)) && trace > Scalar(0)))
    return false;
  Eigen::Matrix<Scalar, 3, 1> m = solver.eigenvectors().col(0);  // Eq. 12
  if (m.z() < Scalar(0)) m = -m;
  out.normal_x = static_cast<float>(m.x());
  out.normal_y = static_cast<float>(m.y());
  out.normal_z = static_cast<float>(m.z());
  out.curvature = static_cast<float>(std::max(Scalar(0), lambda(0)) / trace);  // Eq. 15
  return true;
}

}  // namespace organized_detail

template <typename PointT>
OrganizedLocalSurfaceEstimation<PointT>::OrganizedLocalSurfaceEstimation() {
  this->feature_name_ = "OrganizedLocalSurfaceEstimation";
}

template <typename PointT>
bool OrganizedLocalSurfaceEstimation<PointT>::initCompute() {
  if (!pcl::PCLBase<PointT>::initCompute()) return false;
  const auto fail = [this](const char* reason) {
    PCL_ERROR("[pcl_greenseg::%s] %s\n", this->getClassName().c_str(), reason);
    this->deinitCompute();
    return false;
  };
  if (this->surface_ && this->surface_ != this->input_)
    return fail("the organized path takes its neighbours from the input cloud itself.");
  this->surface_ = this->input_;
  this->fake_surface_ = true;
  const auto& cloud = *this->input_;
  if (cloud.height <= 1 || static_cast<std::size_t>(cloud.width) * cloud.height != cloud.size())
    return fail("the input cloud is not organized.");
  if (!projection_.valid()) return fail("no image projection was set.");
  if (!(this->search_radius_ > 0.0)) return fail("the search radius r must be positive.");

  valid_.assign(cloud.size(), 0);
  // Planar coordinates for the exact pass; pixels outside P_valid sit far away, so the
  // sphere test drops them without a branch (finite: 0 * far stays 0).
  constexpr float kFar = 1e15F;
  xs_.assign(cloud.size(), kFar);
  ys_.assign(cloud.size(), kFar);
  zs_.assign(cloud.size(), kFar);
  if (surface_indices_) {
    for (const auto i : *surface_indices_)
      if (i >= 0 && static_cast<std::size_t>(i) < cloud.size()) valid_[i] = 1;
  } else {
    for (std::size_t i = 0; i < cloud.size(); ++i)
      valid_[i] = cloud[i].getVector3fMap().allFinite() ? 1 : 0;
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!valid_[i]) continue;
    xs_[i] = cloud[i].x, ys_[i] = cloud[i].y, zs_[i] = cloud[i].z;
  }
  buildMomentTables();
  buildTiles();
  NeighbourhoodBracket::Thresholds thresholds;
  thresholds.n_neighbors = decisions_.n_neighbors;
  thresholds.rho_min = decisions_.rho_min;
  thresholds.kappa_max = decisions_.kappa_max;
  thresholds.kappa_noise = decisions_.kappa_noise;
  bracket_ = NeighbourhoodBracket(thresholds);
  return true;
}

template <typename PointT>
void OrganizedLocalSurfaceEstimation<PointT>::buildMomentTables() {
  const auto& cloud = *this->input_;
  const std::size_t width = cloud.width, height = cloud.height;
  origin_ = projection_.cloudToCamera().inverse().translation();

  // Fixed point: exact integer sums. The unit is 0.1 mm unless the extent of the points
  // would let sum(p p^T) overflow 63 bits, then coarser.
  float extent = 1e-3F;
  std::size_t count = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!valid_[i]) continue;
    extent = std::max(extent, (cloud[i].getVector3fMap() - origin_).cwiseAbs().maxCoeff());
    ++count;
  }
  const double limit = std::sqrt(4.0e18 / static_cast<double>(std::max<std::size_t>(count, 1)));
  scale_ = std::min(1e4, limit / static_cast<double>(extent));

  const std::size_t stride = (width + 1) * kChannels;
  moments_.resize((height + 1) * stride);
  std::fill(moments_.begin(), moments_.begin() + static_cast<std::ptrdiff_t>(stride), 0);
  for (std::size_t v = 0; v < height; ++v) {
    std::int64_t row[kChannels] = {};
    const std::int64_t* above = moments_.data() + v * stride;
    std::int64_t* here = moments_.data() + (v + 1) * stride;
    for (int c = 0; c < kChannels; ++c) here[c] = 0;
    for (std::size_t u = 0; u < width; ++u) {
      const std::size_t i = v * width + u;
      if (valid_[i]) {
        const Eigen::Vector3f q = cloud[i].getVector3fMap() - origin_;
        const std::int64_t x = std::llround(q.x() * scale_), y = std::llround(q.y() * scale_),
                           z = std::llround(q.z() * scale_);
        row[0] += 1, row[1] += x, row[2] += y, row[3] += z;
        row[4] += x * x, row[5] += x * y, row[6] += x * z;
        row[7] += y * y, row[8] += y * z, row[9] += z * z;
      }
      const std::size_t at = (u + 1) * kChannels;
      for (int c = 0; c < kChannels; ++c) here[at + c] = above[at + c] + row[c];
    }
  }
}

template <typename PointT>
void OrganizedLocalSurfaceEstimation<PointT>::TileGrid::reset(int tiles_across, int tiles_down) {
  across = (tiles_across + kSuper - 1) / kSuper * kSuper;
  down = tiles_down;
  const std::size_t n = static_cast<std::size_t>(across) * down;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (auto* lo : {&lo_x, &lo_y, &lo_z}) lo->assign(n, kInf);
  for (auto* hi : {&hi_x, &hi_y, &hi_z}) hi->assign(n, -kInf);
  raw.assign(n * kChannels, 0.0);
}

namespace organized_detail {

/// Adds q (about the origin, double) to raw moments n, sum q, sum q q^T.
inline void addRawPoint(const Eigen::Vector3d& q, double* raw) {
  raw[0] += 1.0, raw[1] += q.x(), raw[2] += q.y(), raw[3] += q.z();
  raw[4] += q.x() * q.x(), raw[5] += q.x() * q.y(), raw[6] += q.x() * q.z();
  raw[7] += q.y() * q.y(), raw[8] += q.y() * q.z(), raw[9] += q.z() * q.z();
}

/// Raw moments about the origin to moments about e (origin coordinates): sum d = S1 - n e,
/// sum d d^T = S2 - e S1^T - S1 e^T + n e e^T. Added into `to`.
inline void addRawAbout(const double* raw, const Eigen::Vector3d& e, double* to) {
  const double n = raw[0], sx = raw[1], sy = raw[2], sz = raw[3];
  to[0] += n;
  to[1] += sx - n * e.x(), to[2] += sy - n * e.y(), to[3] += sz - n * e.z();
  to[4] += raw[4] - 2.0 * e.x() * sx + n * e.x() * e.x();
  to[5] += raw[5] - e.x() * sy - e.y() * sx + n * e.x() * e.y();
  to[6] += raw[6] - e.x() * sz - e.z() * sx + n * e.x() * e.z();
  to[7] += raw[7] - 2.0 * e.y() * sy + n * e.y() * e.y();
  to[8] += raw[8] - e.y() * sz - e.z() * sy + n * e.y() * e.z();
  to[9] += raw[9] - 2.0 * e.z() * sz + n * e.z() * e.z();
}

}  // namespace organized_detail

template <typename PointT>
void OrganizedLocalSurfaceEstimation<PointT>::buildTiles() {
  const auto& cloud = *this->input_;
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  const int tiles_across = (width + kTile - 1) / kTile;
  const int tiles_down = (height + kTile - 1) / kTile;
  tiles_.reset(tiles_across, tiles_down);
  const Eigen::Vector3d origin = origin_.cast<double>();
  for (int v = 0; v < height; ++v) {
    const std::size_t row = static_cast<std::size_t>(v / kTile) * tiles_.across;
    for (int u = 0; u < width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * width + u;
      if (!valid_[i]) continue;
      const std::size_t k = row + u / kTile;
      const Eigen::Vector3f q = cloud[i].getVector3fMap();
      tiles_.lo_x[k] = std::min(tiles_.lo_x[k], q.x()),
      tiles_.hi_x[k] = std::max(tiles_.hi_x[k], q.x());
      tiles_.lo_y[k] = std::min(tiles_.lo_y[k], q.y()),
      tiles_.hi_y[k] = std::max(tiles_.hi_y[k], q.y());
      tiles_.lo_z[k] = std::min(tiles_.lo_z[k], q.z()),
      tiles_.hi_z[k] = std::max(tiles_.hi_z[k], q.z());
      organized_detail::addRawPoint(q.cast<double>() - origin, tiles_.raw.data() + k * kChannels);
    }
  }
  // Super-tiles of kSuper x kSuper tiles, so that most of a large sphere is decided
  // kSuper^2 tiles at a time.
  supers_.reset((tiles_across + kSuper - 1) / kSuper, (tiles_down + kSuper - 1) / kSuper);
  for (int ty = 0; ty < tiles_down; ++ty) {
    for (int tx = 0; tx < tiles_across; ++tx) {
      const std::size_t k = static_cast<std::size_t>(ty) * tiles_.across + tx;
      if (tiles_.raw[k * kChannels] == 0.0) continue;
      const std::size_t j = static_cast<std::size_t>(ty / kSuper) * supers_.across + tx / kSuper;
      supers_.lo_x[j] = std::min(supers_.lo_x[j], tiles_.lo_x[k]);
      supers_.lo_y[j] = std::min(supers_.lo_y[j], tiles_.lo_y[k]);
      supers_.lo_z[j] = std::min(supers_.lo_z[j], tiles_.lo_z[k]);
      supers_.hi_x[j] = std::max(supers_.hi_x[j], tiles_.hi_x[k]);
      supers_.hi_y[j] = std::max(supers_.hi_y[j], tiles_.hi_y[k]);
      supers_.hi_z[j] = std::max(supers_.hi_z[j], tiles_.hi_z[k]);
      for (int c = 0; c < kChannels; ++c)
        supers_.raw[j * kChannels + c] += tiles_.raw[k * kChannels + c];
    }
  }
}

template <typename PointT>
void OrganizedLocalSurfaceEstimation<PointT>::sphereTiles(const Eigen::Vector3f& p, float r2,
                                                          int u0, int v0, int u1, int v1,
                                                          double* inner, double* outer) {
  using organized_detail::Float4;
  using organized_detail::Int4;
  // Whole-tile decisions keep a relative margin of 1e-4 on r^2: far more than the float
  // rounding of the box distances or of FLANN's d^2, so a tile called inside has every
  // point inside by FLANN's test, and one called outside none.
  const float in2 = r2 * (1.0F - 1e-4F), out2 = r2 * (1.0F + 1e-4F);
  const Float4 px = {p.x(), p.x(), p.x(), p.x()}, py = {p.y(), p.y(), p.y(), p.y()},
               pz = {p.z(), p.z(), p.z(), p.z()}, zero = {0.0F, 0.0F, 0.0F, 0.0F},
               inside2 = {in2, in2, in2, in2}, outside2 = {out2, out2, out2, out2};
  // Four boxes of a grid at once: lane l says inside (all points within the sphere),
  // outside (none), or neither.
  const auto classify = [&](const TileGrid& g, std::size_t k, Int4& inside, Int4& outside) {
    Float4 lx, ly, lz, hx, hy, hz;
    std::memcpy(&lx, g.lo_x.data() + k, sizeof(lx));
    std::memcpy(&ly, g.lo_y.data() + k, sizeof(ly));
    std::memcpy(&lz, g.lo_z.data() + k, sizeof(lz));
    std::memcpy(&hx, g.hi_x.data() + k, sizeof(hx));
    std::memcpy(&hy, g.hi_y.data() + k, sizeof(hy));
    std::memcpy(&hz, g.hi_z.data() + k, sizeof(hz));
    const auto gap = [&zero](Float4 lo, Float4 hi, Float4 c) {
      const Float4 a = lo - c, b = c - hi;
      const Float4 m = a > b ? a : b;
      return m > zero ? m : zero;
    };
    const auto reach = [](Float4 lo, Float4 hi, Float4 c) {
      const Float4 a = c - lo, b = hi - c;  // both >= 0 when c is inside [lo, hi]
      const Float4 abs_a = a < 0 ? -a : a, abs_b = b < 0 ? -b : b;
      return abs_a > abs_b ? abs_a : abs_b;
    };
    const Float4 gx = gap(lx, hx, px), gy = gap(ly, hy, py), gz = gap(lz, hz, pz);
    const Float4 fx = reach(lx, hx, px), fy = reach(ly, hy, py), fz = reach(lz, hz, pz);
    const Float4 near2 = gx * gx + gy * gy + gz * gz, far2 = fx * fx + fy * fy + fz * fz;
    outside = near2 > outside2;  // empty boxes: +inf
    inside = far2 < inside2;
  };
  straddling_.clear();
  double whole[kChannels] = {};     // raw moments of the tiles wholly inside
  double straddle[kChannels] = {};  // raw moments of the straddling tiles, whole
  const auto addRaw = [](const double* raw, double* to) {
    for (int c = 0; c < kChannels; ++c) to[c] += raw[c];
  };
  // Lane masks as bits: a loop over the set bits mispredicts once, a branch per lane often.
  const auto bits = [](const Int4& lanes) {
    return static_cast<unsigned>((lanes[0] & 1) | (lanes[1] & 2) | (lanes[2] & 4) | (lanes[3] & 8));
  };
  const auto lowest = [](unsigned& mask) {
    const int lane = __builtin_ctz(mask);
    mask &= mask - 1;
    return lane;
  };
  constexpr int kSpan = kTile * kSuper;
  const int tiles_down = tiles_.down;
  const int sx_first = u0 / kSpan, sx_last = u1 / kSpan;
  for (int sy = v0 / kSpan; sy <= v1 / kSpan; ++sy) {
    const int ty1 = std::min(tiles_down, (sy + 1) * kSuper) - 1;
    for (int group = sx_first / 4 * 4; group <= sx_last; group += 4) {
      Int4 super_inside, super_outside;
      const std::size_t super_k0 = static_cast<std::size_t>(sy) * supers_.across + group;
      classify(supers_, super_k0, super_inside, super_outside);
      // Lanes of the group outside the window's super-tile columns are skipped.
      const unsigned in_window = (0xFu << std::max(0, sx_first - group)) &
                                 (0xFu >> std::max(0, group + 3 - sx_last)) & 0xFu;
      unsigned inside = bits(super_inside) & in_window;
      unsigned open = ~(bits(super_outside) | bits(super_inside)) & in_window;
      while (inside) addRaw(supers_.raw.data() + (super_k0 + lowest(inside)) * kChannels, whole);
      while (open) {
        const int sx = group + lowest(open);
        for (int ty = sy * kSuper; ty <= ty1; ++ty) {
          const std::size_t k0 = static_cast<std::size_t>(ty) * tiles_.across + sx * kSuper;
          Int4 tile_inside, tile_outside;
          classify(tiles_, k0, tile_inside, tile_outside);
          unsigned tiles_in = bits(tile_inside);
          unsigned tiles_open = ~(bits(tile_outside) | tiles_in) & 0xFu;
          while (tiles_in) addRaw(tiles_.raw.data() + (k0 + lowest(tiles_in)) * kChannels, whole);
          while (tiles_open) {
            const int t = lowest(tiles_open);
            addRaw(tiles_.raw.data() + (k0 + t) * kChannels, straddle);
            straddling_.push_back({(sx * kSuper + t) * kTile, ty * kTile});
          }
        }
      }
    }
  }
  const Eigen::Vector3d e = (p - origin_).cast<double>();
  organized_detail::addRawAbout(whole, e, inner);
  addRaw(whole, straddle);
  organized_detail::addRawAbout(straddle, e, outer);
}

template <typename PointT>
void OrganizedLocalSurfaceEstimation<PointT>::straddlingPoints(const Eigen::Vector3f& p, float r2,
                                                               double* sums) const {
  const int width = static_cast<int>(this->input_->width);
  const int height = static_cast<int>(this->input_->height);
  // In float lanes about p: a few hundred points per lane at most and d d^T below r^2, so
  // the lanes keep ~1e-6 relative, far below any margin of a label.
  organized_detail::RowMoments moments;
  for (const auto& corner : straddling_) {
    const int x0 = corner.first, x1 = std::min(width, x0 + kTile) - 1;
    const int y1 = std::min(height, corner.second + kTile) - 1;
    for (int y = corner.second; y <= y1; ++y) {
      const std::size_t at = static_cast<std::size_t>(y) * width + x0;
      organized_detail::accumulateRow(xs_.data() + at, ys_.data() + at, zs_.data() + at,
                                      x1 - x0 + 1, p, r2, moments);
    }
  }
  organized_detail::reduceMoments(moments, sums);
}

template <typename PointT>
void OrganizedLocalSurfaceEstimation<PointT>::boxSums(int u0, int v0, int u1, int v1,
                                                      std::int64_t* sums) const {
  const std::size_t stride = (static_cast<std::size_t>(this->input_->width) + 1) * kChannels;
  const std::int64_t* t00 = moments_.data() + v0 * stride + u0 * kChannels;
  const std::int64_t* t01 = moments_.data() + v0 * stride + (u1 + 1) * kChannels;
  const std::int64_t* t10 = moments_.data() + (v1 + 1) * stride + u0 * kChannels;
  const std::int64_t* t11 = moments_.data() + (v1 + 1) * stride + (u1 + 1) * kChannels;
  for (int c = 0; c < kChannels; ++c) sums[c] = t11[c] - t01[c] - t10[c] + t00[c];
}

template <typename PointT>
Eigen::Matrix3d OrganizedLocalSurfaceEstimation<PointT>::scaledCovariance(const std::int64_t* s) {
  // n^2 C = n S_ab - S_a S_b, exactly in 128-bit integers, then rounded once to double.
  using organized_detail::Int128;
  const auto centred = [s](int ab, int a, int b) {
    return static_cast<double>(Int128(s[0]) * s[ab] - Int128(s[a]) * s[b]);
  };
  Eigen::Matrix3d c;
  c(0, 0) = centred(4, 1, 1), c(0, 1) = centred(5, 1, 2), c(0, 2) = centred(6, 1, 3);
  c(1, 1) = centred(7, 2, 2), c(1, 2) = centred(8, 2, 3), c(2, 2) = centred(9, 3, 3);
  c(1, 0) = c(0, 1), c(2, 0) = c(0, 2), c(2, 1) = c(1, 2);
  return c;
}

template <typename PointT>
bool OrganizedLocalSurfaceEstimation<PointT>::estimateBox(pcl::index_t i, pcl::Normal& out,
                                                          int& count) const {
  using organized_detail::Int128;
  const auto& cloud = *this->input_;
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  const int u = i % width, v = i / width;
  const float r = static_cast<float>(this->search_radius_);
  const Eigen::Vector3f p = cloud[i].getVector3fMap();
  const Eigen::Vector3f pc = projection_.toCamera(p);
  if (!(pc.z() > r)) return false;

  // The disk of radius r on the surface through p parallel to the ground plane, seen in the
  // image: the pixel Jacobian of that plane at p (ray-plane intersections half a pixel apart).
  const Eigen::Vector3f n = projection_.cloudToCamera().linear() * plane_.normal;
  const Eigen::Vector3f ray = pc / pc.z();
  const float n_dot_p = n.dot(pc);
  if (!(std::abs(n.dot(ray)) >= margins_.min_cos_incidence * ray.norm())) return false;
  const auto onPlane = [&](float du, float dv) {
    const Eigen::Vector3f d(ray.x() + du / projection_.fx(), ray.y() + dv / projection_.fy(), 1.0F);
    return Eigen::Vector3f(d * (n_dot_p / n.dot(d)));
  };
  const Eigen::Vector3f ju = onPlane(0.5F, 0.0F) - onPlane(-0.5F, 0.0F);
  const Eigen::Vector3f jv = onPlane(0.0F, 0.5F) - onPlane(0.0F, -0.5F);
  const double g11 = ju.squaredNorm(), g12 = ju.dot(jv), g22 = jv.squaredNorm();
  const double det = g11 * g22 - g12 * g12;
  if (!(det > 0.0)) return false;
  // Image covariance of the ellipse: (r^2 / 4) (J^T J)^-1; a box of half width A has A(A+1)/3.
  const double quarter_r2 = 0.25 * static_cast<double>(r) * r;
  const auto halfWidth = [](double variance) {
    return std::max(1,
                    static_cast<int>(std::lround((-1.0 + std::sqrt(1.0 + 12.0 * variance)) / 2)));
  };
  const int a = halfWidth(quarter_r2 * g22 / det), b = halfWidth(quarter_r2 * g11 / det);
  const int u0 = std::max(0, u - a), u1 = std::min(width - 1, u + a);
  const int v0 = std::max(0, v - b), v1 = std::min(height - 1, v + b);

  std::int64_t s[kChannels];
  boxSums(u0, v0, u1, v1, s);
  const std::int64_t box_n = s[0];
  if (box_n < 3) return false;

  constexpr double kPi = 3.14159265358979323846;
  const double ellipse_area = kPi * quarter_r2 * 4.0 / std::sqrt(det);
  const double box_area = static_cast<double>(2 * a + 1) * (2 * b + 1);
  const double count_estimate = static_cast<double>(box_n) * ellipse_area / box_area;
  if (count_estimate < margins_.neighbours * decisions_.n_neighbors) return false;

  const Eigen::Matrix3d c = scaledCovariance(s);  // n^2 C, Eq. 11
  const double trace = c.trace();
  if (!(trace > 0.0)) return false;
  const Eigen::Matrix3f unit_trace = (c / trace).cast<float>();
  // Closed-form eigen decomposition: the box answer is an estimate with margins anyway.
  if (!organized_detail::surfaceFromCovariance(unit_trace, out, true)) return false;

  // Points of the box far outside the sphere (a depth discontinuity: a table edge over the
  // floor) raise the in-plane spread about p above the disk's; the box moments on the plane
  // give A(A+1)/3 |J_u|^2 + B(B+1)/3 |J_v|^2. Off-plane noise (far Kinect depth terraces)
  // is taken out: it is kappa's business, bounded below.
  const Eigen::Vector3f pq = (p - origin_) * static_cast<float>(scale_);
  const std::int64_t px = std::llround(pq.x()), py = std::llround(pq.y()),
                     pz = std::llround(pq.z());
  const Int128 sum_sq = Int128(s[4]) + s[7] + s[9] -
                        2 * (Int128(px) * s[1] + Int128(py) * s[2] + Int128(pz) * s[3]) +
                        Int128(box_n) * (Int128(px) * px + Int128(py) * py + Int128(pz) * pz);
  const double msd = static_cast<double>(sum_sq) / static_cast<double>(box_n) / (scale_ * scale_);
  const double box_trace = trace / (static_cast<double>(box_n) * box_n) / (scale_ * scale_);
  const double in_plane = msd - box_trace * out.curvature;
  const double disk_msd = a * (a + 1) / 3.0 * g11 + b * (b + 1) / 3.0 * g22;
  if (!(in_plane <= margins_.spread * disk_msd)) return false;

  // Certified only if no threshold lies within its margin of the box answer. A few points
  // of another surface inside the box (an edge in front or behind) raise kappa and tilt
  // the normal a little, never the other way: so a box "candidate" is trusted, a box
  // rejection only when the normal is far off the plane's (a wall, the side of an object).
  const float rho = std::abs(out.normal_x * plane_.normal.x() + out.normal_y * plane_.normal.y() +
                             out.normal_z * plane_.normal.z());
  const float kappa = out.curvature;
  const float dk = margins_.kappa;
  const bool candidate = rho >= decisions_.rho_min && kappa <= decisions_.kappa_max;
  if (candidate) {
    if (rho < decisions_.rho_min + margins_.rho || kappa > decisions_.kappa_max * (1.0F - dk))
      return false;
    // What the box may have missed: the sphere lies inside the conservative window, so its
    // energy off the box plane, sum (m^T (q - c))^2, is at most the window's. That bounds
    // the sphere's lambda_min, hence kappa: another surface anywhere within r shows here.
    int half_u = 0, half_v = 0;
    projection_.window(p, r, half_u, half_v);
    std::int64_t w[kChannels];
    boxSums(std::max(0, u - half_u), std::max(0, v - half_v), std::min(width - 1, u + half_u),
            std::min(height - 1, v + half_v), w);
    const Eigen::Vector3d m(out.normal_x, out.normal_y, out.normal_z);
    const Eigen::Vector3d box_mean(s[1], s[2], s[3]), window_mean(w[1], w[2], w[3]);
    const double nw = static_cast<double>(w[0]);
    const double m_offset = m.dot(window_mean / nw - box_mean / static_cast<double>(box_n));
    const double off_plane =
        (m.dot(scaledCovariance(w) * m) / nw + nw * m_offset * m_offset) / (scale_ * scale_);
    const double kappa_limit = decisions_.kappa_max * margins_.kappa_bound;
    // Another surface may lie within r: the bracket of the tiles decides.
    if (!(off_plane / count_estimate / box_trace <= kappa_limit)) return false;
  } else {
    // A rejection must not come from points outside the sphere: their spread gives them away.
    if (!(rho <= decisions_.rho_min - margins_.rho_reject) ||
        !(in_plane <= margins_.reject_spread * disk_msd) ||
        std::abs(kappa - decisions_.kappa_noise) < dk * decisions_.kappa_noise)
      return false;
  }
  count = static_cast<int>(std::lround(count_estimate));
  return true;
}

template <typename PointT>
void OrganizedLocalSurfaceEstimation<PointT>::estimateSphere(pcl::index_t i, pcl::Normal& out,
                                                             int& count) {
  const auto& cloud = *this->input_;
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  const int u = i % width, v = i / width;
  const float r = static_cast<float>(this->search_radius_);
  const float r2 = r * r;
  const Eigen::Vector3f p = cloud[i].getVector3fMap();
  int half_u = 0, half_v = 0;
  projection_.window(p, r, half_u, half_v);
  const int u0 = std::max(0, u - std::min(half_u, width)), u1 = std::min(width - 1, u + half_u);
  const int v0 = std::max(0, v - std::min(half_v, height)), v1 = std::min(height - 1, v + half_v);

  // The tiles bracket the sphere; often that settles the label (NeighbourhoodBracket).
  double sums[10] = {}, outer[10] = {};
  sphereTiles(p, r2, u0, v0, u1, v1, sums, outer);
  if (!exact_only_ && bracket_.decide(sums, outer, plane_.normal.template cast<double>(), out,
                                      count) != NeighbourhoodBracket::Verdict::kUncertain)
    return;

  // Eq. 10: the kd-tree's sphere, exactly: the straddling tiles point by point.
  ++exact_count_;
  straddlingPoints(p, r2, sums);
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  out.normal_x = out.normal_y = out.normal_z = out.curvature = kNaN;
  count = static_cast<int>(std::lround(sums[0]));
  if (count < decisions_.n_neighbors || count < 3) return;

  // Eq. 11: C = E[d d^T] - E[d] E[d]^T about p.
  const double inv_n = 1.0 / sums[0];
  const Eigen::Vector3d mean(sums[1] * inv_n, sums[2] * inv_n, sums[3] * inv_n);
  Eigen::Matrix3d covariance;
  covariance << sums[4], sums[5], sums[6], sums[5], sums[7], sums[8], sums[6], sums[8], sums[9];
  covariance = covariance * inv_n - mean * mean.transpose();
  organized_detail::surfaceFromCovariance(covariance, out, true);
}

template <typename PointT>
void OrganizedLocalSurfaceEstimation<PointT>::estimate(pcl::index_t i, pcl::Normal& out,
                                                       int& count) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  out.normal_x = out.normal_y = out.normal_z = out.curvature = kNaN;
  count = 0;
  if (!(*this->input_)[i].getVector3fMap().allFinite()) return;
  if (!exact_only_ && estimateBox(i, out, count)) return;
  out.normal_x = out.normal_y = out.normal_z = out.curvature = kNaN;
  estimateSphere(i, out, count);
}

template <typename PointT>
void OrganizedLocalSurfaceEstimation<PointT>::computeFeature(PointCloudOut& output) {
  exact_count_ = 0;
  neighbour_counts_.resize(this->indices_->size());
  for (std::size_t k = 0; k < this->indices_->size(); ++k)
    estimate((*this->indices_)[k], output[k], neighbour_counts_[k]);
}

template <typename PointT>
void OrganizedLocalSurfaceEstimation<PointT>::computeAligned(pcl::PointCloud<pcl::Normal>& normals,
                                                             std::vector<std::uint32_t>* counts) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  pcl::Normal none;
  none.normal_x = none.normal_y = none.normal_z = none.curvature = kNaN;
  const std::size_t n = this->input_ ? this->input_->size() : 0;
  normals.resize(n);
  std::fill(normals.begin(), normals.end(), none);
  if (this->input_) {
    normals.width = this->input_->width;
    normals.height = this->input_->height;
    normals.header = this->input_->header;
  }
  if (counts) counts->assign(n, 0);
  exact_count_ = 0;
  neighbour_counts_.clear();
  if (!initCompute()) return;
  // Written in place: no per-index output cloud to allocate and scatter.
  for (const auto i : *this->indices_) {
    int count = 0;
    estimate(i, normals[i], count);
    if (counts) (*counts)[i] = static_cast<std::uint32_t>(count);
  }
  this->deinitCompute();
}

}  // namespace pcl_greenseg
