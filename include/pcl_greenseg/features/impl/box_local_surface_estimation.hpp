#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "pcl_greenseg/features/box_local_surface_estimation.h"
#include "pcl_greenseg/features/impl/surface_from_moments.hpp"
#include "pcl_greenseg/features/impl/surface_input.hpp"
#include "pcl_greenseg/features/sphere_row_copies.h"

namespace pcl_greenseg {

template <typename PointT>
BoxLocalSurfaceEstimation<PointT>::BoxLocalSurfaceEstimation() {
  this->feature_name_ = "BoxLocalSurfaceEstimation";
}

template <typename PointT>
bool BoxLocalSurfaceEstimation<PointT>::initCompute() {
  if (!pcl::PCLBase<PointT>::initCompute()) return false;
  if (!surface_detail::takeInputAsSurface<PointT>(this->getClassName(), this->input_,
                                                  this->surface_, this->fake_surface_,
                                                  this->search_radius_, &projection_)) {
    this->deinitCompute();
    return false;
  }
  const auto& cloud = *this->input_;
  gate_used_ = gate_ > 0.0F ? gate_ : static_cast<float>(this->search_radius_);
  valid_.assign(cloud.size(), kNone);
  camera_centre_ = projection_.cloudToCamera().inverse().translation();
  std::size_t below = 0;
  surface_detail::forEachSurfacePoint(cloud, surface_indices_, [&](std::size_t i) {
    const Eigen::Vector3f p = cloud[i].getVector3fMap();
    if (!p.allFinite()) return;
    if (rayDistance(p) <= gate_used_) {
      valid_[i] = kWithinGate;
    } else if (plane_.signedDistance(p) < 0.0F) {
      valid_[i] = kBelowGate;
      ++below;
    } else {
      valid_[i] = kAboveGate;
    }
  });
  // The second layer only where it can answer a box: on a table scene almost nothing lies
  // beyond the gate below the plane, and the layer would double the table's work.
  layers_ = below_boxes_ && below >= static_cast<std::size_t>(std::max(min_neighbours_, 1)) ? 2 : 1;
  buildSphereCopies();
  // Any orthonormal basis of the plane: the box's half widths are the norms of the
  // projection's Jacobian rows on the plane, which do not depend on the basis.
  const Eigen::Vector3f n = projection_.cloudToCamera().linear() * plane_.normal;
  tangent_u_ = n.unitOrthogonal();
  tangent_v_ = n.cross(tangent_u_).normalized();
  buildTables();
  const std::size_t cells = static_cast<std::size_t>(cells_u_) * cells_v_;
  answers_.resize(cells * layers_);  // a first frame touches only the layers it has
  done_.assign(cells, 0);
  blocks_u_ = (cells_u_ + 1) / 2;
  const std::size_t blocks = static_cast<std::size_t>(blocks_u_) * ((cells_v_ + 1) / 2);
  block_answers_.resize(blocks * layers_);
  block_done_.assign(blocks, 0);
  refinement_.assign(cloud.size(), kFinal);
  return true;
}

template <typename PointT>
void BoxLocalSurfaceEstimation<PointT>::buildSphereCopies() {
  copyRowsByParity(*this->input_, valid_, soa_x_, soa_y_, soa_z_);  // kNone is 0
}

template <typename PointT>
void BoxLocalSurfaceEstimation<PointT>::buildTables() {
  const auto& cloud = *this->input_;
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  cells_u_ = (width + kCell - 1) / kCell;
  cells_v_ = (height + kCell - 1) / kCell;
  const std::size_t entry = entrySize();
  const std::size_t stride = static_cast<std::size_t>(cells_u_ + 1) * entry;
  table_.resize(stride * (cells_v_ + 1));
  std::fill_n(table_.begin(), stride, 0.0);
  row_.resize(static_cast<std::size_t>(cells_u_) * entry);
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
    const int v_end = std::min(height, (cv + 1) * kCell);
    for (int v = cv * kCell; v < v_end; ++v) {
      const std::size_t row_start = static_cast<std::size_t>(v) * width;
      for (int u = 0; u < width; ++u) {
        const std::uint8_t state = valid_[row_start + u];
        const int layer = state == kWithinGate ? 0 : state == kBelowGate && layers_ > 1 ? 1 : -1;
        if (layer < 0) {
          if (state == kAboveGate && layers_ > 1)
            row_[static_cast<std::size_t>(u / kCell) * entry + kAboveCount] += 1.0;
          continue;
        }
        const Eigen::Vector3d q =
            cloud[row_start + u].getVector3fMap().template cast<double>() - origin_;
        const double m[kChannels] = {1.0,           q.x(),         q.y(),         q.z(),
                                     q.x() * q.x(), q.x() * q.y(), q.x() * q.z(), q.y() * q.y(),
                                     q.y() * q.z(), q.z() * q.z()};
        double* s = &row_[static_cast<std::size_t>(u / kCell) * entry + layer * kChannels];
        for (int c = 0; c < kChannels; ++c) s[c] += m[c];
      }
    }
    const double* above = &table_[static_cast<std::size_t>(cv) * stride];
    double* here = &table_[static_cast<std::size_t>(cv + 1) * stride];
    std::fill_n(here, entry, 0.0);
    double running[kMaxLayers * kChannels + 1] = {};
    for (int cu = 0; cu < cells_u_; ++cu) {
      const double* s = &row_[static_cast<std::size_t>(cu) * entry];
      double* out = here + static_cast<std::size_t>(cu + 1) * entry;
      const double* up = above + static_cast<std::size_t>(cu + 1) * entry;
      for (std::size_t c = 0; c < entry; ++c) {
        running[c] += s[c];
        out[c] = up[c] + running[c];
      }
    }
  }
}

template <typename PointT>
void BoxLocalSurfaceEstimation<PointT>::estimateBox(pcl::index_t i, Answer& answer,
                                                    int layer) const {
  answer.normal = surface_detail::noNormal();
  answer.count = 0;
  const auto& cloud = *this->input_;
  const int width = static_cast<int>(cloud.width);
  const Eigen::Vector3f c = projection_.toCamera(cloud[i].getVector3fMap());
  if (!(c.z() > 0.0F)) return;
  // The projection's Jacobian on the plane's tangents: image offset per metre on the plane.
  const float inv_z = 1.0F / c.z(), tx = c.x() * inv_z, ty = c.y() * inv_z;
  const auto du = [&](const Eigen::Vector3f& e) {
    return projection_.fx() * (e.x() - tx * e.z()) * inv_z;
  };
  const auto dv = [&](const Eigen::Vector3f& e) {
    return projection_.fy() * (e.y() - ty * e.z()) * inv_z;
  };
  Eigen::Matrix2d jacobian;
  jacobian << du(tangent_u_), du(tangent_v_), dv(tangent_u_), dv(tangent_v_);
  const double det = std::abs(jacobian.determinant());
  if (!(det > 0.0)) return;
  const double r = this->search_radius_;
  const float half_u = static_cast<float>(box_side_ * r * jacobian.row(0).norm());
  const float half_v = static_cast<float>(box_side_ * r * jacobian.row(1).norm());
  // Cell edges nearest to the box's (pixel centres at u + 0.5), at least the point's cell.
  const int column = static_cast<int>(i % width), row = static_cast<int>(i / width);
  const float pu = static_cast<float>(column) + 0.5F;
  const float pv = static_cast<float>(row) + 0.5F;
  const auto edges = [](float centre, float half, int& first, int& last) {
    first = static_cast<int>(std::lround((centre - half) / kCell));
    last = static_cast<int>(std::lround((centre + half) / kCell)) - 1;
    const int own = static_cast<int>(centre) / kCell;
    first = std::min(first, own);
    last = std::max(last, own);
  };
  int cu0 = 0, cu1 = 0, cv0 = 0, cv1 = 0;
  answer.half_width = std::min(half_u, half_v);
  edges(pu, half_u, cu0, cu1);
  edges(pv, half_v, cv0, cv1);
  // The quantized box on the plane: its area and in-plane spread against the disk's
  // (pi r^2 and r^2 / 2), for |N_i| and for the spread kappa divides by. Beyond the image's
  // edge there are no points, as for the sphere.
  const double box_u = 0.5 * (cu1 - cu0 + 1) * kCell, box_v = 0.5 * (cv1 - cv0 + 1) * kCell;
  const double count_scale = 3.14159265358979 * r * r * det / (4.0 * box_u * box_v);
  const Eigen::Matrix2d inverse = jacobian.inverse();
  const Eigen::Matrix2d spread =
      inverse * Eigen::Vector2d(box_u * box_u / 3.0, box_v * box_v / 3.0).asDiagonal() *
      inverse.transpose();
  const double spread_scale = 0.5 * r * r / spread.trace();
  cu0 = std::max(cu0, 0);
  cv0 = std::max(cv0, 0);
  cu1 = std::min(cu1, cells_u_ - 1);
  cv1 = std::min(cv1, cells_v_ - 1);
  const std::size_t entry = entrySize();
  const std::size_t stride = static_cast<std::size_t>(cells_u_ + 1) * entry;
  const double* a = &table_[static_cast<std::size_t>(cv0) * stride + std::size_t(cu0) * entry];
  const double* b = &table_[static_cast<std::size_t>(cv0) * stride + std::size_t(cu1 + 1) * entry];
  const double* e = &table_[static_cast<std::size_t>(cv1 + 1) * stride + std::size_t(cu0) * entry];
  const double* d =
      &table_[static_cast<std::size_t>(cv1 + 1) * stride + std::size_t(cu1 + 1) * entry];
  const auto box = [&](std::size_t k) { return d[k] - b[k] - e[k] + a[k]; };
  const std::size_t at = static_cast<std::size_t>(layer) * kChannels;
  double sums[kChannels];
  for (int k = 0; k < kChannels; ++k) sums[k] = box(at + k);
  // |N_i| of a point below the gate counts every valid point of the box: the noise that
  // spread the floor over the gate's three sides does not thin it (the density rule of
  // -profile field would call it noise).
  const double all = layer == 0 ? sums[0] : sums[0] + box(0) + box(kAboveCount);
  answer.count = static_cast<std::uint32_t>(std::lround(std::max(0.0, all * count_scale)));
  if (answer.count < static_cast<std::uint32_t>(std::max(min_neighbours_, 0))) return;
  if (!surface_detail::surfaceOfMoments(sums, answer.normal)) return;  // Eqs. 11, 12
  answer.mean = (origin_ + Eigen::Vector3d(sums[1], sums[2], sums[3]) / sums[0]).cast<float>();
  // Eq. 15 over the disk's spread: lambda_0 / (lambda_0 + s (lambda_1 + lambda_2)).
  const double kappa = answer.normal.curvature;
  answer.normal.curvature = static_cast<float>(kappa / (kappa + (1.0 - kappa) * spread_scale));
}

template <typename PointT>
void BoxLocalSurfaceEstimation<PointT>::estimateSphere(pcl::index_t i, Answer& answer, int min_step,
                                                       int samples_per_half) const {
  answer.normal = surface_detail::noNormal();
  answer.count = 0;
  const auto& cloud = *this->input_;
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  const Eigen::Vector3f p = cloud[i].getVector3fMap();
  const float r = static_cast<float>(this->search_radius_), r2 = r * r;
  int half_u = 0, half_v = 0;
  projection_.window(p, r, half_u, half_v);  // holds every point within r
  // At least min_step, and coarser where the window is wide (a point near the camera):
  // about 2 samples_per_half + 1 rows across, which a 5 cm patch's moments do not miss.
  const int wide = std::max(half_u, half_v);
  const int step = samples_per_half > 0
                       ? std::max(min_step, (wide + samples_per_half - 1) / samples_per_half)
                       : min_step;
  const int column = static_cast<int>(i % width), row = static_cast<int>(i / width);
  // The pixels of the point's own lattice: the sample does not depend on where the window
  // starts, and the point is one of them. Rows every step-th, columns every second (every
  // one at step 1), contiguous in the row's copy of the centre's column parity.
  const auto first = [](int centre, int half, int stride) {
    return centre - std::min(half, centre) / stride * stride;
  };
  const int column_step = std::min(step, 2);
  const int u_end = std::min(width - 1, column + half_u);
  const int v_end = std::min(height - 1, row + half_v);
  const int u_first = first(column, half_u, column_step);
  const std::size_t half_width = (static_cast<std::size_t>(width) + 1) / 2;
  SphereRowMoments moments;  // about p: the moments of a 5 cm sphere need no origin shift
  // The window's runs in row order, handed over a batch at a time.
  constexpr int kBatch = 64;
  std::array<SphereRowMoments::Run, kBatch> runs;
  int batched = 0;
  const auto flush = [&]() {
    moments.addRuns(soa_x_.data(), soa_y_.data(), soa_z_.data(), runs.data(), batched, p.x(), p.y(),
                    p.z(), r2);
    batched = 0;
  };
  const auto addRun = [&](std::size_t row_start, int u0, int u1) {  // u0, u1 of one parity
    if (u1 < u0) return;
    const std::size_t at = row_start + (u0 & 1) * half_width + static_cast<std::size_t>(u0 >> 1);
    runs[batched++] = {at, (u1 - u0) / 2 + 1};
    if (batched == kBatch) flush();
  };
  for (int v = first(row, half_v, step); v <= v_end; v += step) {
    const std::size_t row_start = static_cast<std::size_t>(v) * 2 * half_width;
    const int last = u_end - ((u_end - u_first) & 1);  // of u_first's parity
    addRun(row_start, u_first, last);
    if (column_step == 1) addRun(row_start, u_first + 1, u_end - ((u_end - u_first - 1) & 1));
  }
  if (batched > 0) flush();
  double sums[kChannels];
  moments.total(sums);
  answer.count =
      static_cast<std::uint32_t>(sums[0]) * static_cast<std::uint32_t>(step * column_step);
  if (answer.count < static_cast<std::uint32_t>(std::max(min_neighbours_, 0))) return;
  if (!surface_detail::surfaceOfMoments(sums, answer.normal)) return;  // Eqs. 11, 12, 15
  answer.mean = p + (Eigen::Vector3d(sums[1], sums[2], sums[3]) / sums[0]).cast<float>();
}

template <typename PointT>
template <typename Write>
void BoxLocalSurfaceEstimation<PointT>::estimateAll(Write write) {
  const auto& cloud = *this->input_;
  const std::size_t width = cloud.width;
  const auto& indices = *this->indices_;
  // Runs of whole block rows, so that no cell or block is in two runs: equal shares of the
  // points, each cut back to the start of its block row. Unsorted indices take one run.
  const std::size_t threads = std::is_sorted(indices.begin(), indices.end())
                                  ? teamSize(threads_, static_cast<std::size_t>(cells_v_))
                                  : 1;
  run_start_[0] = 0;
  const std::size_t row_pixels = width * kBlock;
  for (std::size_t t = 1; t < threads; ++t) {
    const auto share = static_cast<std::size_t>(indices[t * indices.size() / threads]);
    const auto first = static_cast<pcl::index_t>(share / row_pixels * row_pixels);
    const auto cut = std::lower_bound(indices.begin(), indices.end(), first) - indices.begin();
    run_start_[t] = std::max(run_start_[t - 1], static_cast<std::size_t>(cut));
  }
  run_start_[threads] = indices.size();
  team_.run(threads, [&](std::size_t t) {
    std::size_t boxes = 0, spheres = 0, decisive = 0;
    for (std::size_t k = run_start_[t]; k < run_start_[t + 1]; ++k) {
      const pcl::index_t i = indices[k];
      const Eigen::Vector3f p = cloud[i].getVector3fMap();
      if (!p.allFinite()) {
        write(k, i, surface_detail::noNormal(), 0U);
        continue;
      }
      const std::size_t cell =
          (static_cast<std::size_t>(i) / width / kCell) * cells_u_ + (i % width) / kCell;
      // A point within the gate takes its box among the gated points when it lies on the
      // surface that box found (within half the gate along its ray). Off it (the foot of a
      // wall, a rail a few centimetres high), and beyond the gate above the plane (the lower
      // part of an object, which the base band takes in), no box stands for its sphere: a
      // box over all points is a strip of ground with a slice of the object, whose fit is a
      // gentle ramp where the sphere sees the object's face. Those points take Eq. 10's
      // sphere itself, sampled. Below the plane nothing stands: a point beyond the gate
      // there takes a box among its like, on the same terms.
      const std::uint8_t state = valid_[i];
      const bool raised = raised_height_ > 0.0F && plane_.signedDistance(p) > raised_height_;
      const int layer = state == kWithinGate ? 0 : state == kBelowGate && layers_ > 1 ? 1 : -1;
      if (layer >= 0 && !raised) {
        const auto slot = static_cast<std::size_t>(layer);
        const auto bit = static_cast<std::uint8_t>(1U << layer);
        const auto onSurface = [&](const Answer& box) {
          return std::isfinite(box.normal.normal_x) &&
                 offAlongRay(p, box.normal.getNormalVector3fMap(), box.mean) <=
                     kOnSurface * gate_used_;
        };
        const std::size_t block =
            (static_cast<std::size_t>(i) / width / kBlock) * blocks_u_ + (i % width) / kBlock;
        Answer& wide = block_answers_[block * layers_ + slot];
        if (wide_box_px_ > 0.0F && (block_done_[block] & bit) && wide.half_width >= wide_box_px_ &&
            onSurface(wide)) {
          refinement_[i] = kBoxed;
          write(k, i, wide.normal, wide.count);
          continue;
        }
        Answer& box = answers_[cell * layers_ + slot];
        if (!(done_[cell] & bit)) {
          done_[cell] |= bit;
          estimateBox(i, box, layer);
          ++boxes;
          if (!(block_done_[block] & bit)) {
            block_done_[block] |= bit;
            wide = box;
          }
        }
        if (onSurface(box)) {
          refinement_[i] = kBoxed;
          write(k, i, box.normal, box.count);
          continue;
        }
      }
      // Each its own: a sphere shared by a cell joins a flat top to the floor through the
      // cells on its rim, which take the answer of a pixel on the top.
      Answer sphere;
      ++spheres;
      if (state == kAboveGate && decisive_rho_ >= 0.0F) {
        // Most of these are an object's face, which five rows of the sphere already reject
        // beyond doubt; the rest take the sampled sphere. Refined exactly either way.
        estimateSphere(i, sphere, sphere_step_, kDecisiveSamples);
        if (rejectsBeyondDoubt(sphere)) {
          refinement_[i] = kSampled;
          ++decisive;
          write(k, i, sphere.normal, sphere.count);
          continue;
        }
      }
      estimateSampledSphere(i, sphere);
      refinement_[i] = sphere_step_ == 1 && sphere_samples_ == 0 ? kFinal : kSampled;
      write(k, i, sphere.normal, sphere.count);
    }
    run_boxes_[t] = boxes;
    run_spheres_[t] = spheres;
    run_decisive_[t] = decisive;
  });
  box_count_ = sphere_count_ = decisive_count_ = 0;
  for (std::size_t t = 0; t < threads; ++t) {
    box_count_ += run_boxes_[t];
    sphere_count_ += run_spheres_[t];
    decisive_count_ += run_decisive_[t];
  }
}

template <typename PointT>
void BoxLocalSurfaceEstimation<PointT>::computeFeature(PointCloudOut& output) {
  estimateAll([&](std::size_t k, pcl::index_t, const pcl::Normal& normal, std::uint32_t) {
    output[k] = normal;
  });
}

template <typename PointT>
void BoxLocalSurfaceEstimation<PointT>::computeAligned(pcl::PointCloud<pcl::Normal>& normals,
                                                       std::vector<std::uint32_t>* counts) {
  box_count_ = sphere_count_ = decisive_count_ = 0;
  if (!initCompute()) {
    surface_detail::resetAligned(this->input_.get(), normals, counts);
    return;
  }
  // estimateAll writes every index, so only the points between them need resetting.
  surface_detail::resetAlignedBetween(this->input_.get(), normals, counts, this->indices_.get());
  estimateAll([&](std::size_t, pcl::index_t i, const pcl::Normal& normal, std::uint32_t count) {
    normals[i] = normal;
    if (counts) (*counts)[i] = count;
  });
  this->deinitCompute();
}

template <typename PointT>
void BoxLocalSurfaceEstimation<PointT>::refineWithSpheres(const pcl::Indices& points,
                                                          pcl::PointCloud<pcl::Normal>& normals,
                                                          std::vector<std::uint32_t>& counts,
                                                          pcl::Indices& refined) {
  const std::size_t size = refinement_.size();
  if (!this->input_ || size != this->input_->size() || normals.size() != size ||
      counts.size() != size)
    return;
  for (const auto i : points) {
    if (i < 0 || static_cast<std::size_t>(i) >= size || refinement_[i] == kFinal) continue;
    Answer sphere;
    if (refinement_[i] == kBoxed)
      estimateSampledSphere(i, sphere);
    else
      estimateSphere(i, sphere, 1, 0);  // every pixel: Eq. 10 exactly
    refinement_[i] = kFinal;
    normals[i] = sphere.normal;
    counts[i] = sphere.count;
    refined.push_back(i);
    ++sphere_count_;
  }
}

}  // namespace pcl_greenseg
