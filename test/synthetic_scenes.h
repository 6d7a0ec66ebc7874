#pragma once

// Precisely built clouds in base_link (x forward, y left, z up, metres) with known answers.

#include <cmath>
#include <cstdint>
#include <limits>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace pcl_greenseg::test {

using Cloud = pcl::PointCloud<pcl::PointXYZL>;

inline pcl::PointXYZL point(float x, float y, float z) {
  pcl::PointXYZL p;
  p.x = x;
  p.y = y;
  p.z = z;
  p.label = 0;
  return p;
}

inline pcl::PointXYZL nanPoint() {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  return point(kNaN, kNaN, kNaN);
}

/// Appends a grid in the plane z = z0 + slope_x * (x - x0) with the given spacing. The
/// offsets of a quarter step keep grid points off the exact r and r_g spheres.
inline void addFloor(Cloud& cloud, float x0, float x1, float y0, float y1, float step,
                     float z0 = 0.0F, float slope_x = 0.0F) {
  const int nx = static_cast<int>(std::lround((x1 - x0) / step)) + 1;
  const int ny = static_cast<int>(std::lround((y1 - y0) / step)) + 1;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const float x = x0 + static_cast<float>(i) * step;
      cloud.push_back(point(x, y0 + static_cast<float>(j) * step, z0 + slope_x * (x - x0)));
    }
}

/// The four vertical faces and the top of an axis-aligned box standing on z = 0.
inline void addBox(Cloud& cloud, float x0, float x1, float y0, float y1, float height, float step) {
  const auto steps = [step](float a, float b) {
    return static_cast<int>(std::lround((b - a) / step));
  };
  for (int k = 0; k <= steps(0.0F, height); ++k) {
    const float z = static_cast<float>(k) * step;
    for (int i = 0; i <= steps(x0, x1); ++i) {
      const float x = x0 + static_cast<float>(i) * step;
      cloud.push_back(point(x, y0, z));
      cloud.push_back(point(x, y1, z));
    }
    for (int j = 1; j < steps(y0, y1); ++j) {
      const float y = y0 + static_cast<float>(j) * step;
      cloud.push_back(point(x0, y, z));
      cloud.push_back(point(x1, y, z));
    }
  }
  for (int i = 1; i < steps(x0, x1); ++i)
    for (int j = 1; j < steps(y0, y1); ++j)
      cloud.push_back(
          point(x0 + static_cast<float>(i) * step, y0 + static_cast<float>(j) * step, height));
}

/// Deterministic scatter (a linear congruential generator, so the cloud is the same
/// everywhere) in a box.
inline void addScatter(Cloud& cloud, int count, float x0, float x1, float y0, float y1, float z0,
                       float z1, std::uint32_t seed = 12345U) {
  std::uint32_t state = seed;
  const auto next = [&state]() {
    state = state * 1664525U + 1013904223U;
    return static_cast<float>(state >> 8) / static_cast<float>(1U << 24);
  };
  for (int k = 0; k < count; ++k) {
    const float x = x0 + (x1 - x0) * next();
    const float y = y0 + (y1 - y0) * next();
    const float z = z0 + (z1 - z0) * next();
    cloud.push_back(point(x, y, z));
  }
}

inline void finishUnorganized(Cloud& cloud) {
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = false;
}

}  // namespace pcl_greenseg::test
