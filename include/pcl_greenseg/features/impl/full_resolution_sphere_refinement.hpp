#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "pcl_greenseg/features/full_resolution_sphere_refinement.h"
#include "pcl_greenseg/features/impl/surface_from_moments.hpp"
#include "pcl_greenseg/features/sphere_row_copies.h"

namespace pcl_greenseg {

template <typename PointT>
float FullResolutionSphereRefinement<PointT>::diskRows(const OrganizedProjection& projection,
                                                       const Eigen::Vector3f& p,
                                                       const Eigen::Vector3f& up, float radius) {
  const Eigen::Vector3f c = projection.toCamera(p);
  if (!(c.z() > radius)) return std::numeric_limits<float>::infinity();
  // v = f_y y / z: its gradient (f_y / z) (0, 1, -y / z), less its part along the normal.
  const Eigen::Vector3f n = projection.cloudToCamera().linear() * up;
  const Eigen::Vector3f g(0.0F, 1.0F, -c.y() / c.z());
  const float in_plane = std::sqrt(std::max(0.0F, g.squaredNorm() - n.dot(g) * n.dot(g)));
  return 2.0F * radius * projection.fy() / c.z() * in_plane;
}

template <typename PointT>
void FullResolutionSphereRefinement<PointT>::ensureRow(int y) {
  if (row_copied_[static_cast<std::size_t>(y)] != 0) return;
  if (!sized_) sizeRowCopies(*cloud_, soa_x_, soa_y_, soa_z_);
  sized_ = true;
  copyRowByParity(*cloud_, *valid_, static_cast<std::size_t>(y), soa_x_, soa_y_, soa_z_);
  row_copied_[static_cast<std::size_t>(y)] = 1;
}

template <typename PointT>
std::uint32_t FullResolutionSphereRefinement<PointT>::sphereAt(int u, int v, int half_u, int half_v,
                                                               pcl::Normal& normal, int row_step,
                                                               int column_step) {
  const auto& cloud = *cloud_;
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  const std::size_t half_width = (static_cast<std::size_t>(width) + 1) / 2;
  row_step = std::max(1, row_step);
  column_step = std::clamp(column_step, 1, 2);
  // The columns of the window of one parity as a run of its row's copy.
  const int u1 = std::min(width - 1, u + half_u);
  const auto addRun = [&](std::size_t copy_row, int first) {
    if (first > u1) return;
    const int last = u1 - ((u1 - first) & 1);
    runs_.push_back({copy_row + (first & 1) * half_width + static_cast<std::size_t>(first >> 1),
                     (last - first) / 2 + 1});
  };
  // Every column, or those of the centre's parity (the centre among them).
  const int u_first = column_step == 1 ? std::max(0, u - half_u) : u - std::min(half_u, u) / 2 * 2;
  runs_.clear();
  const int first = v - (std::min(half_v, v) / row_step) * row_step;
  for (int y = first; y <= std::min(height - 1, v + half_v); y += row_step) {
    ensureRow(y);  // a run reads past its end into rows not copied: masked (SphereRowMoments)
    const std::size_t copy_row = static_cast<std::size_t>(y) * 2 * half_width;
    addRun(copy_row, u_first);
    if (column_step == 1) addRun(copy_row, u_first + 1);
  }
  const auto& centre = cloud[static_cast<std::size_t>(v) * width + u];
  SphereRowMoments moments;
  moments.addRuns(soa_x_.data(), soa_y_.data(), soa_z_.data(), runs_.data(),
                  static_cast<int>(runs_.size()), centre.x, centre.y, centre.z,
                  radius_ * radius_);  // Eq. 10
  double sums[SphereRowMoments::kChannels];
  moments.total(sums);
  const auto count =
      static_cast<std::uint32_t>(sums[0]) * static_cast<std::uint32_t>(row_step * column_step);
  if (static_cast<int>(count) < min_neighbours_ ||
      !surface_detail::surfaceOfMoments(sums, normal))  // Eqs. 11-12, 15
    normal = surface_detail::noNormal();
  return count;
}

template <typename PointT>
void FullResolutionSphereRefinement<PointT>::refine(
    const OrganizedProjection& projection, const Eigen::Vector3f& up, const PointCloud& lattice,
    const pcl::Indices& points, pcl::PointCloud<pcl::Normal>& normals,
    std::vector<std::uint32_t>& counts, pcl::Indices& refined) {
  if (!enabled() || !projection.valid()) return;
  const int S = decimation_;
  const auto share = static_cast<std::uint32_t>(S * S);
  const auto lattice_width = static_cast<pcl::index_t>(lattice.width);
  // Lattice pixel (i, j) is pixel (S i, S j): the full-resolution model is the lattice's
  // scaled by S, residual too.
  OrganizedProjection full;
  full.set(S * projection.fx(), S * projection.fy(), S * projection.cx(), S * projection.cy(),
           projection.cloudToCamera().inverse(), S * projection.residual());
  for (const auto i : points) {
    const Eigen::Vector3f p = lattice[i].getVector3fMap();
    // The lattice holds a disk of this many rows or more well enough.
    if (!(diskRows(projection, p, up, radius_) < static_cast<float>(max_lattice_rows_))) continue;
    int half_u = 0, half_v = 0;
    if (!full.window(p, radius_, half_u, half_v)) continue;
    const int u = static_cast<int>(i % lattice_width) * S;
    const int v = static_cast<int>(i / lattice_width) * S;
    const std::uint32_t count = sphereAt(u, v, half_u, half_v, normals[i]);
    counts[i] = (count + share - 1) / share;
    refined.push_back(i);
  }
}

}  // namespace pcl_greenseg
