#include "frame_resampler.h"

#include <cmath>
#include <cstddef>
#include <limits>

#include "pcl_greenseg/features/organized_projection.h"

namespace pcl_greenseg::tools {

namespace {

bool hasDepth(const pcl::PointXYZL& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && p.z > 0.0F;
}

/// Source index of target pixel k of n over a source of m pixels (pixel centres aligned).
int sourcePixel(int k, int n, int m) {
  return static_cast<int>((static_cast<long long>(2 * k + 1) * m) / (2LL * n));
}

}  // namespace

bool toPinholeDepth(const pcl::PointCloud<pcl::PointXYZL>& camera_cloud, PinholeDepth& depth,
                    std::string& error) {
  pcl::Indices valid;
  for (std::size_t i = 0; i < camera_cloud.size(); ++i)
    if (hasDepth(camera_cloud[i])) valid.push_back(static_cast<pcl::index_t>(i));
  OrganizedProjection projection;
  std::string why;
  if (!projection.fit(camera_cloud, valid, Eigen::Isometry3f::Identity(), &why)) {
    error = "not an organized pinhole image in the camera frame: " + why;
    return false;
  }
  depth.width = static_cast<int>(camera_cloud.width);
  depth.height = static_cast<int>(camera_cloud.height);
  depth.fx = projection.fx();
  depth.fy = projection.fy();
  depth.cx = projection.cx();
  depth.cy = projection.cy();
  depth.z.assign(camera_cloud.size(), std::numeric_limits<float>::quiet_NaN());
  for (const pcl::index_t i : valid) depth.z[i] = camera_cloud[i].z;
  return true;
}

PinholeDepth resizeNearest(const PinholeDepth& depth, int width, int height) {
  PinholeDepth out;
  out.width = width;
  out.height = height;
  const float su = static_cast<float>(width) / static_cast<float>(depth.width);
  const float sv = static_cast<float>(height) / static_cast<float>(depth.height);
  out.fx = depth.fx * su;
  out.fy = depth.fy * sv;
  out.cx = (depth.cx + 0.5F) * su - 0.5F;
  out.cy = (depth.cy + 0.5F) * sv - 0.5F;
  out.z.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (int v = 0; v < height; ++v) {
    const int sv_pixel = sourcePixel(v, height, depth.height);
    for (int u = 0; u < width; ++u) {
      const int su_pixel = sourcePixel(u, width, depth.width);
      out.z[static_cast<std::size_t>(v) * width + u] =
          depth.z[static_cast<std::size_t>(sv_pixel) * depth.width + su_pixel];
    }
  }
  return out;
}

void backProject(const PinholeDepth& depth, pcl::PointCloud<pcl::PointXYZL>& cloud) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  cloud.resize(depth.z.size());
  cloud.width = static_cast<std::uint32_t>(depth.width);
  cloud.height = static_cast<std::uint32_t>(depth.height);
  bool dense = true;
  for (int v = 0; v < depth.height; ++v) {
    const float ry = (static_cast<float>(v) - depth.cy) / depth.fy;
    for (int u = 0; u < depth.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * depth.width + u;
      const float z = depth.z[i];
      pcl::PointXYZL& p = cloud[i];
      p.label = 0;
      if (!(z > 0.0F)) {
        p.x = p.y = p.z = kNaN;
        dense = false;
        continue;
      }
      p.x = z * (static_cast<float>(u) - depth.cx) / depth.fx;
      p.y = z * ry;
      p.z = z;
    }
  }
  cloud.is_dense = dense;
}

}  // namespace pcl_greenseg::tools
