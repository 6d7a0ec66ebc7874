#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <pcl/point_cloud.h>

#include "pcl_greenseg/features/sphere_row_moments.h"

namespace pcl_greenseg {

/// The structure-of-arrays copies SphereRowMoments reads, of an organized cloud: x, y and z
/// of every pixel whose `valid` entry is non-zero and SphereRowMoments::kFar elsewhere, each
/// image row as its even columns and then its odd ones (so that a sphere's pixels of either
/// parity are one contiguous run), padded by kLanes. Each entry is written once: the
/// copies of a stream are rebuilt every frame, and a fill of kFar first would write them
/// twice. sizeRowCopies, then copyRowByParity for each row wanted (in any order), gives the
/// same entries as copyRowsByParity for those rows.
template <typename PointT>
void sizeRowCopies(const pcl::PointCloud<PointT>& cloud, std::vector<float>& x,
                   std::vector<float>& y, std::vector<float>& z) {
  constexpr float kFar = SphereRowMoments::kFar;
  const std::size_t height = cloud.height, row_size = 2 * ((cloud.width + 1) / 2);
  const std::size_t size = row_size * height + SphereRowMoments::kLanes;
  x.resize(size);
  y.resize(size);
  z.resize(size);
  for (std::size_t at = row_size * height; at < size; ++at) x[at] = y[at] = z[at] = kFar;
}

/// Row v of the copies (sized by sizeRowCopies).
template <typename PointT>
void copyRowByParity(const pcl::PointCloud<PointT>& cloud, const std::vector<std::uint8_t>& valid,
                     std::size_t v, std::vector<float>& x, std::vector<float>& y,
                     std::vector<float>& z) {
  constexpr float kFar = SphereRowMoments::kFar;
  const std::size_t width = cloud.width, half_width = (width + 1) / 2;
  const std::size_t row = v * width, copy_row = v * 2 * half_width;
  for (std::size_t u = 0; u < width; ++u) {
    const std::size_t at = copy_row + (u & 1) * half_width + (u >> 1);
    const bool in = valid[row + u] != 0;
    x[at] = in ? cloud[row + u].x : kFar;
    y[at] = in ? cloud[row + u].y : kFar;
    z[at] = in ? cloud[row + u].z : kFar;
  }
  if (width % 2 == 1) {  // the odd columns' half has one entry more than they fill
    const std::size_t at = copy_row + half_width + width / 2;
    x[at] = y[at] = z[at] = kFar;
  }
}

/// Every row of the copies.
template <typename PointT>
void copyRowsByParity(const pcl::PointCloud<PointT>& cloud, const std::vector<std::uint8_t>& valid,
                      std::vector<float>& x, std::vector<float>& y, std::vector<float>& z) {
  sizeRowCopies(cloud, x, y, z);
  for (std::size_t v = 0; v < cloud.height; ++v) copyRowByParity(cloud, valid, v, x, y, z);
}

}  // namespace pcl_greenseg
