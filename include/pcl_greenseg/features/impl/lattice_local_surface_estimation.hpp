#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "pcl_greenseg/features/impl/surface_from_moments.hpp"
#include "pcl_greenseg/features/impl/surface_input.hpp"
#include "pcl_greenseg/features/lattice_local_surface_estimation.h"

namespace pcl_greenseg {

template <typename PointT>
LatticeLocalSurfaceEstimation<PointT>::LatticeLocalSurfaceEstimation() {
  this->feature_name_ = "LatticeLocalSurfaceEstimation";
}

template <typename PointT>
bool LatticeLocalSurfaceEstimation<PointT>::initCompute() {
  if (!pcl::PCLBase<PointT>::initCompute()) return false;
  if (!surface_detail::takeInputAsSurface<PointT>(this->getClassName(), this->input_,
                                                  this->surface_, this->fake_surface_,
                                                  this->search_radius_, &projection_)) {
    this->deinitCompute();
    return false;
  }
  const auto& cloud = *this->input_;
  valid_.assign(cloud.size(), 0);
  surface_detail::forEachSurfacePoint(cloud, surface_indices_,
                                      [&](std::size_t i) { valid_[i] = 1; });
  camera_normal_ = projection_.cloudToCamera().linear() * plane_.normal;
  buildCellTables();
  markDepthSteps();
  return true;
}

template <typename PointT>
void LatticeLocalSurfaceEstimation<PointT>::buildCellTables() {
  const auto& cloud = *this->input_;
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  cells_u_ = (width + cell_ - 1) / cell_;
  cells_v_ = (height + cell_ - 1) / cell_;
  const std::size_t stride = static_cast<std::size_t>(cells_u_ + 1) * kChannels;
  table_.assign(stride * (cells_v_ + 1), 0.0);
  row_.resize(static_cast<std::size_t>(cells_u_) * kChannels);
  // Moments about a point of the frame: double keeps the box covariances' cancellation
  // (|p| ~ metres, spreads ~ millimetres) far below the noise.
  origin_.setZero();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (valid_[i]) {
      origin_ = cloud[i].getVector3fMap().template cast<double>();
      break;
    }
  }
  for (int cv = 0; cv < cells_v_; ++cv) {
    std::fill(row_.begin(), row_.end(), 0.0);
    const int v_end = std::min(height, (cv + 1) * cell_);
    for (int v = cv * cell_; v < v_end; ++v) {
      const std::size_t row_start = static_cast<std::size_t>(v) * width;
      for (int u = 0; u < width; ++u) {
        if (!valid_[row_start + u]) continue;
        const Eigen::Vector3d q =
            cloud[row_start + u].getVector3fMap().template cast<double>() - origin_;
        double* s = &row_[static_cast<std::size_t>(u / cell_) * kChannels];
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
    }
    const double* above = &table_[static_cast<std::size_t>(cv) * stride];
    double* here = &table_[static_cast<std::size_t>(cv + 1) * stride];
    double running[kChannels] = {};
    for (int cu = 0; cu < cells_u_; ++cu) {
      const double* s = &row_[static_cast<std::size_t>(cu) * kChannels];
      double* out = here + static_cast<std::size_t>(cu + 1) * kChannels;
      const double* up = above + static_cast<std::size_t>(cu + 1) * kChannels;
      for (int c = 0; c < kChannels; ++c) {
        running[c] += s[c];
        out[c] = up[c] + running[c];
      }
    }
  }
}

template <typename PointT>
void LatticeLocalSurfaceEstimation<PointT>::markDepthSteps() {
  // A valid pixel more than step_ from a valid 4-neighbour is a step pixel (valid_ = 2).
  const auto& cloud = *this->input_;
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  const float step = static_cast<float>(kDepthStep * this->search_radius_);
  const float step2 = step * step;
  const auto apart = [&](std::size_t a, std::size_t b) {
    return valid_[b] != 0 &&
           (cloud[a].getVector3fMap() - cloud[b].getVector3fMap()).squaredNorm() > step2;
  };
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * width + u;
      if (!valid_[i]) continue;
      if ((u + 1 < width && apart(i, i + 1)) || (v + 1 < height && apart(i, i + width))) {
        valid_[i] = 2;
        if (u + 1 < width && apart(i, i + 1)) valid_[i + 1] |= 4;
        if (v + 1 < height && apart(i, i + width)) valid_[i + width] |= 4;
      }
    }
  }
  step_row_start_.assign(static_cast<std::size_t>(height) + 1, 0);
  step_columns_.clear();
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      std::uint8_t& flag = valid_[static_cast<std::size_t>(v) * width + u];
      if (flag & 4) flag = 2;
      if (flag == 2) step_columns_.push_back(u);
    }
    step_row_start_[v + 1] = static_cast<int>(step_columns_.size());
  }
}

template <typename PointT>
void LatticeLocalSurfaceEstimation<PointT>::boxSums(int cu0, int cv0, int cu1, int cv1,
                                                    double* sums) const {
  const std::size_t stride = static_cast<std::size_t>(cells_u_ + 1) * kChannels;
  const double* a = &table_[static_cast<std::size_t>(cv0) * stride + cu0 * kChannels];
  const double* b = &table_[static_cast<std::size_t>(cv0) * stride + (cu1 + 1) * kChannels];
  const double* c = &table_[static_cast<std::size_t>(cv1 + 1) * stride + cu0 * kChannels];
  const double* d = &table_[static_cast<std::size_t>(cv1 + 1) * stride + (cu1 + 1) * kChannels];
  for (int k = 0; k < kChannels; ++k) sums[k] = d[k] - b[k] - c[k] + a[k];
}

template <typename PointT>
void LatticeLocalSurfaceEstimation<PointT>::estimateRegion(int cu, int cv, int span,
                                                           CellAnswer& answer) const {
  const double r = this->search_radius_;
  answer.normal = surface_detail::noNormal();
  answer.count = 0;
  answer.sample = true;

  const int cu_end = std::min(cells_u_ - 1, cu + span - 1);
  const int cv_end = std::min(cells_v_ - 1, cv + span - 1);
  double own[kChannels];
  boxSums(cu, cv, cu_end, cv_end, own);
  if (!(own[0] > 0.0)) return;
  const Eigen::Vector3d p = origin_ + Eigen::Vector3d(own[1], own[2], own[3]) / own[0];
  const Eigen::Vector3f pc = projection_.toCamera(p.cast<float>());
  if (!(pc.z() > r)) return;

  // The disk of radius r on the surface through p parallel to the ground plane, seen in
  // the image: the plane's displacement per pixel along u and v (rays half a pixel apart).
  const Eigen::Vector3f& n = camera_normal_;
  const Eigen::Vector3f ray = pc / pc.z();
  const float n_dot_p = n.dot(pc), n_dot_ray = n.dot(ray);
  constexpr float kMinCosIncidence = 0.2F;  // grazing: the ellipse is no guide
  if (!(n_dot_ray * n_dot_ray >= kMinCosIncidence * kMinCosIncidence * ray.squaredNorm())) return;
  const auto across = [&](const Eigen::Vector3f& e) {
    const float n_dot_e = n.dot(e);
    const float q = n_dot_p / (n_dot_ray * n_dot_ray - n_dot_e * n_dot_e);
    return Eigen::Vector3f(ray * (-2.0F * n_dot_e * q) + e * (2.0F * n_dot_ray * q));
  };
  const Eigen::Vector3f ju = across(Eigen::Vector3f(0.5F / projection_.fx(), 0.0F, 0.0F));
  const Eigen::Vector3f jv = across(Eigen::Vector3f(0.0F, 0.5F / projection_.fy(), 0.0F));
  const double g11 = ju.squaredNorm(), g12 = ju.dot(jv), g22 = jv.squaredNorm();
  const double det = g11 * g22 - g12 * g12;
  if (!(det > 0.0)) return;

  // The whole sphere lies in the conservative window of OrganizedProjection: when the
  // window holds one clean plane, so does the sphere, and its answer is the plane's.
  int half_u = 0, half_v = 0;
  if (!projection_.windowInCamera(pc, static_cast<float>(r), half_u, half_v)) return;
  // The region's window: every cell within the window of any of its pixels.
  const auto cells = [this](int half) { return std::max(1, (half + cell_ - 1) / cell_); };
  const int wu = cells(half_u), wv = cells(half_v);
  const int wu0 = std::max(0, cu - wu), wv0 = std::max(0, cv - wv);
  const int wu1 = std::min(cells_u_ - 1, cu_end + wu), wv1 = std::min(cells_v_ - 1, cv_end + wv);
  double s[kChannels];
  boxSums(wu0, wv0, wu1, wv1, s);
  if (s[0] < 3.0) return;
  const double inv_n = 1.0 / s[0];
  const Eigen::Vector3d mean(s[1] * inv_n, s[2] * inv_n, s[3] * inv_n);
  Eigen::Matrix3d c;  // Eq. 11
  c << s[4] * inv_n, s[5] * inv_n, s[6] * inv_n, s[5] * inv_n, s[7] * inv_n, s[8] * inv_n,
      s[6] * inv_n, s[8] * inv_n, s[9] * inv_n;
  c -= mean * mean.transpose();
  pcl::Normal normal;
  if (!surface_detail::surfaceOf(c, normal)) return;
  const float rho =
      std::abs(normal.normal_x * plane_.normal.x() + normal.normal_y * plane_.normal.y() +
               normal.normal_z * plane_.normal.z());
  if (!(rho >= decisions_.rho_min + clear_rho_)) return;

  // |N_i|: the points of the plane in the ellipse, from the window's density on the plane.
  constexpr double kPi = 3.14159265358979323846;
  const auto& cloud = *this->input_;
  const int u0 = wu0 * cell_, v0 = wv0 * cell_;
  const int u1 = std::min(static_cast<int>(cloud.width), (wu1 + 1) * cell_);
  const int v1 = std::min(static_cast<int>(cloud.height), (wv1 + 1) * cell_);
  const double ellipse_area = kPi * r * r / std::sqrt(det);
  const double window_area = static_cast<double>(u1 - u0) * (v1 - v0);
  const double count = std::floor(s[0] * std::min(1.0, ellipse_area / window_area));
  if (count < std::max(3, decisions_.n_neighbors)) return;  // sparse: the count decides noise
  // One clean plane: the sphere's energy off the window's plane is at most the window's,
  // so its lambda_0 is at most that over |N_i|, and its kappa at most that over the disk's
  // spread (r^2 / 2). A few points of another surface in the window fail this; they
  // decide the label of the points next to them.
  const double off_plane = static_cast<double>(normal.curvature) * c.trace() * s[0];
  const double kappa_bound = off_plane / (count * 0.5 * r * r);
  if (!(kappa_bound <= clear_kappa_ * decisions_.kappa_max)) return;
  answer.count = static_cast<std::uint32_t>(count);
  answer.sample = false;
  answer.normal = normal;
}

template <typename PointT>
void LatticeLocalSurfaceEstimation<PointT>::sampleSphere(pcl::index_t i, int reach,
                                                         pcl::Normal& out,
                                                         std::uint32_t& count) const {
  const auto& cloud = *this->input_;
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  const float r = static_cast<float>(this->search_radius_);
  out = surface_detail::noNormal();
  count = 0;
  const Eigen::Vector3f p = cloud[i].getVector3fMap();
  int half_u = 0, half_v = 0;
  if (!projection_.window(p, r, half_u, half_v)) {
    half_u = width;
    half_v = height;
  }
  // At most max_step_ pixels apart: a patch of another surface a few pixels across (the
  // 5 % of a sphere that decide kappa at a rim) is never stepped over.
  const auto stepFor = [&](int half) {
    return std::min(max_step_,
                    std::max(1, (std::min(half, std::max(width, height)) + reach - 1) / reach));
  };
  const int step_u = stepFor(half_u), step_v = stepFor(half_v);
  const int reach_u = (std::min(half_u, width) + step_u - 1) / step_u;
  const int reach_v = (std::min(half_v, height) + step_v - 1) / step_v;
  const int u = static_cast<int>(i % width), v = static_cast<int>(i / width);
  const float r2 = r * r;
  // Offsets from p are at most r: float sums of a few thousand of them lose nothing kappa
  // could see. Each grid sample stands for the step's area of one surface; the pixels at
  // depth steps (flying pixels, rims: 1-2 pixels wide, which a grid steps over) are all
  // taken, each for itself.
  float m[kChannels] = {};
  const auto add = [&](const PointT& q, float weight) {
    const float x = q.x - p.x(), y = q.y - p.y(), z = q.z - p.z();
    if (!(x * x + y * y + z * z <= r2)) return;  // Eq. 10
    const float wx = weight * x, wy = weight * y, wz = weight * z;
    m[0] += weight;
    m[1] += wx;
    m[2] += wy;
    m[3] += wz;
    m[4] += wx * x;
    m[5] += wx * y;
    m[6] += wx * z;
    m[7] += wy * y;
    m[8] += wy * z;
    m[9] += wz * z;
  };
  const float grid_weight = static_cast<float>(step_u * step_v);
  for (int dv = -reach_v; dv <= reach_v; ++dv) {
    const int sv = v + dv * step_v;
    if (sv < 0 || sv >= height) continue;
    const std::size_t row = static_cast<std::size_t>(sv) * width;
    for (int du = -reach_u; du <= reach_u; ++du) {
      const int su = u + du * step_u;
      if (su < 0 || su >= width || valid_[row + su] != 1) continue;  // 2: a step pixel
      add(cloud[row + su], grid_weight);
    }
  }
  const int v0 = std::max(0, v - half_v), v1 = std::min(height - 1, v + half_v);
  const int u0 = u - half_u, u1 = u + half_u;
  for (int sv = v0; sv <= v1; ++sv) {
    const int* begin = step_columns_.data() + step_row_start_[sv];
    const int* end = step_columns_.data() + step_row_start_[sv + 1];
    const std::size_t row = static_cast<std::size_t>(sv) * width;
    for (const int* c = std::lower_bound(begin, end, u0); c != end && *c <= u1; ++c)
      add(cloud[row + *c], 1.0F);
  }
  count = static_cast<std::uint32_t>(m[0]);
  if (count < static_cast<std::uint32_t>(std::max(0, decisions_.n_neighbors))) return;
  surface_detail::surfaceOfMoments(m, out);
}

template <typename PointT>
bool LatticeLocalSurfaceEstimation<PointT>::nearThreshold(const pcl::Normal& surface,
                                                          std::uint32_t count) const {
  const auto n = static_cast<std::uint32_t>(std::max(0, decisions_.n_neighbors));
  if (count < n) return count * 2 >= n;
  if (!std::isfinite(surface.curvature)) return false;
  const float rho =
      std::abs(surface.normal_x * plane_.normal.x() + surface.normal_y * plane_.normal.y() +
               surface.normal_z * plane_.normal.z());
  const float kappa = surface.curvature;
  return count < 2 * n || std::abs(rho - decisions_.rho_min) < 0.04F ||
         std::abs(kappa - decisions_.kappa_max) < 0.4F * decisions_.kappa_max ||
         std::abs(kappa - decisions_.kappa_noise) < 0.3F * decisions_.kappa_noise;
}

template <typename PointT>
template <typename Write>
void LatticeLocalSurfaceEstimation<PointT>::estimateAll(Write write) {
  const auto& cloud = *this->input_;
  const int width = static_cast<int>(cloud.width);
  groups_u_ = (cells_u_ + kReuseCells - 1) / kReuseCells;
  const int groups_v = (cells_v_ + kReuseCells - 1) / kReuseCells;
  sampled_.resize(static_cast<std::size_t>(groups_u_) * groups_v);
  wanted_.assign(sampled_.size(), 0);
  blocks_u_ = (cells_u_ + kBlockCells - 1) / kBlockCells;
  const int blocks_v = (cells_v_ + kBlockCells - 1) / kBlockCells;
  block_answers_.resize(static_cast<std::size_t>(blocks_u_) * blocks_v);
  block_wanted_.assign(block_answers_.size(), 0);
  const auto cellOf = [&](pcl::index_t i, int& cu, int& cv) {
    cu = static_cast<int>(i % width) / cell_;
    cv = static_cast<int>(i / width) / cell_;
  };
  const auto blockOf = [&](int cu, int cv) {
    return static_cast<std::size_t>(cv / kBlockCells) * blocks_u_ + cu / kBlockCells;
  };
  // Most of a frame is open floor: one window test settles a whole block of cells.
  for (const auto i : *this->indices_) {
    int cu = 0, cv = 0;
    cellOf(i, cu, cv);
    const std::size_t block = blockOf(cu, cv);
    if (!block_wanted_[block]) {
      block_wanted_[block] = 1;
      estimateRegion(cu - cu % kBlockCells, cv - cv % kBlockCells, kBlockCells,
                     block_answers_[block]);
    }
  }
  // A sampled sphere is drawn around the first point of its group of cells; the group's
  // other points take it when they are within r / 5 of that point (the same surface, the
  // same sphere to within the sampling's own noise) and its answer is clear of the
  // thresholds, else their own.
  const float near2 = static_cast<float>(0.04 * this->search_radius_ * this->search_radius_);
  sampled_count_ = 0;
  for (std::size_t k = 0; k < this->indices_->size(); ++k) {
    const pcl::index_t i = (*this->indices_)[k];
    int cu = 0, cv = 0;
    cellOf(i, cu, cv);
    const CellAnswer& block = block_answers_[blockOf(cu, cv)];
    if (!block.sample) {
      write(k, i, block.normal, block.count);
      continue;
    }
    // A block that is not one clean plane is near another surface: its cells' own
    // windows rarely are (under 8 % on the mOSD frames), so they are not tested.
    const std::size_t group =
        static_cast<std::size_t>(cv / kReuseCells) * groups_u_ + cu / kReuseCells;
    if (!wanted_[group]) {
      wanted_[group] = 1;
      sampled_[group].around = -1;
    }
    SampledSphere& first = sampled_[group];
    if (first.around >= 0 && first.clear &&
        (cloud[i].getVector3fMap() - cloud[first.around].getVector3fMap()).squaredNorm() <= near2) {
      write(k, i, first.normal, first.count);
      continue;
    }
    ++sampled_count_;
    pcl::Normal normal;
    std::uint32_t count = 0;
    sampleSphere(i, kCoarseReach, normal, count);
    const bool near = nearThreshold(normal, count);
    if (near) sampleSphere(i, kFineReach, normal, count);  // the sampling's noise could decide
    if (first.around < 0) first = SampledSphere{normal, count, i, !near};
    write(k, i, normal, count);
  }
}

template <typename PointT>
void LatticeLocalSurfaceEstimation<PointT>::computeFeature(PointCloudOut& output) {
  counts_.resize(this->indices_->size());
  estimateAll([&](std::size_t k, pcl::index_t, const pcl::Normal& normal, std::uint32_t count) {
    output[k] = normal;
    counts_[k] = count;
  });
}

template <typename PointT>
void LatticeLocalSurfaceEstimation<PointT>::computeAligned(pcl::PointCloud<pcl::Normal>& normals,
                                                           std::vector<std::uint32_t>* counts) {
  surface_detail::resetAligned(this->input_.get(), normals, counts);
  sampled_count_ = 0;
  if (!initCompute()) return;
  // Written in place: no per-index output cloud to fill and scatter.
  estimateAll([&](std::size_t, pcl::index_t i, const pcl::Normal& normal, std::uint32_t count) {
    normals[i] = normal;
    if (counts) (*counts)[i] = count;
  });
  this->deinitCompute();
}

}  // namespace pcl_greenseg
