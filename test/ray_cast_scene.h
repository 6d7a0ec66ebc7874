// Depth images ray-cast from a pinhole camera onto a floor z = 0 and axis-aligned boxes in
// base_link: organized clouds whose every pixel is known exactly, for the tests of the
// organized path and of the comparison methods.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Geometry>

namespace pcl_greenseg::test {

struct Box {
  Eigen::Vector3f lo, hi;
};

struct PinholeImage {
  int width = 320, height = 240;
  float f = 280.0F, cx = 159.5F, cy = 119.5F;
};

/// Where the floor gives no return (a dark strip, a hole): false at (x, y).
using FloorReturns = std::function<bool(float x, float y)>;

/// Nearest hit of a base_link ray with the floor (where it returns) and the boxes;
/// infinity when nothing is hit.
inline float castRay(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                     const std::vector<Box>& boxes, const FloorReturns& floor_returns) {
  float best = std::numeric_limits<float>::infinity();
  if (direction.z() < 0.0F) {
    const float t = -origin.z() / direction.z();
    if (!floor_returns ||
        floor_returns(origin.x() + t * direction.x(), origin.y() + t * direction.y()))
      best = t;
  }
  for (const Box& box : boxes) {  // slab test
    float t_near = 0.0F, t_far = best;
    for (int k = 0; k < 3; ++k) {
      const float a = (box.lo[k] - origin[k]) / direction[k];
      const float b = (box.hi[k] - origin[k]) / direction[k];
      t_near = std::max(t_near, std::min(a, b));
      t_far = std::min(t_far, std::max(a, b));
    }
    if (t_near <= t_far) best = t_near;
  }
  return best;
}

/// The organized optical-frame cloud of `image` from a camera at `mount` (camera ->
/// base_link); NaN beyond max_range. noise_m > 0 scales every depth by 1 + U(-noise, noise)
/// from a fixed seed.
inline pcl::PointCloud<pcl::PointXYZL> renderDepth(const PinholeImage& image,
                                                   const Eigen::Isometry3f& mount,
                                                   const std::vector<Box>& boxes,
                                                   const FloorReturns& floor_returns = {},
                                                   float noise_m = 0.0F, float max_range = 4.0F) {
  pcl::PointCloud<pcl::PointXYZL> camera;
  camera.width = static_cast<std::uint32_t>(image.width);
  camera.height = static_cast<std::uint32_t>(image.height);
  camera.is_dense = false;
  camera.resize(static_cast<std::size_t>(image.width) * image.height);
  std::mt19937 rng(7U);
  std::uniform_real_distribution<float> jitter(-noise_m, noise_m);
  const Eigen::Matrix3f rotation = mount.linear();
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const Eigen::Vector3f ray((u - image.cx) / image.f, (v - image.cy) / image.f, 1.0F);
      const float t = castRay(mount.translation(), rotation * ray, boxes, floor_returns);
      pcl::PointXYZL& point = camera[static_cast<std::size_t>(v) * image.width + u];
      point.label = 0;
      if (!std::isfinite(t) || t > max_range) {
        point.x = point.y = point.z = std::numeric_limits<float>::quiet_NaN();
        continue;
      }
      const float depth = t * (1.0F + (noise_m > 0.0F ? jitter(rng) : 0.0F));
      point.getVector3fMap() = ray * depth;
    }
  }
  return camera;
}

}  // namespace pcl_greenseg::test
