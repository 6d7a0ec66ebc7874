#pragma once

#include <algorithm>

#include "pcl_greenseg/features/centroid_grid.h"

namespace pcl_greenseg {

template <typename Visit>
void CentroidGrid::forEachWithin(const Eigen::Vector3f& q, Visit visit) const {
  if (cubes_.empty()) return;
  const std::int64_t cx = cube(q.x()), cy = cube(q.y()), cz = cube(q.z());
  const std::int64_t z0 = std::max<std::int64_t>(cz - 1, 0);
  const std::int64_t z1 = std::min<std::int64_t>(cz + 1, kMaxCube);
  for (std::int64_t x = std::max<std::int64_t>(cx - 1, 0); x <= std::min(cx + 1, kMaxCube); ++x) {
    for (std::int64_t y = std::max<std::int64_t>(cy - 1, 0); y <= std::min(cy + 1, kMaxCube); ++y) {
      // The three cubes z0..z1 of column (x, y) are consecutive keys.
      const std::uint64_t last = key(x, y, z1);
      auto c = std::lower_bound(cubes_.begin(), cubes_.end(), key(x, y, z0));
      for (; c != cubes_.end() && *c <= last; ++c) {
        const auto k = static_cast<std::size_t>(c - cubes_.begin());
        for (std::uint32_t at = cube_begin_[k]; at < cube_begin_[k + 1]; ++at) {
          // FLANN's L2_Simple: query minus point, squares summed x, y, z.
          const float dx = q.x() - x_[at], dy = q.y() - y_[at], dz = q.z() - z_[at];
          float d2 = dx * dx;
          d2 += dy * dy;
          d2 += dz * dz;
          if (d2 < r2_) visit(index_[at], d2);
        }
      }
    }
  }
}

}  // namespace pcl_greenseg
