#pragma once

// Real frames at other sensor resolutions, for the benchmarks: the organized camera-frame
// cloud becomes a depth image with its pinhole intrinsics (measured from the cloud by
// OrganizedProjection::fit), the depth image is resized nearest-neighbour with the field of
// view kept, and it is back-projected with the scaled intrinsics. The result is a consistent
// pinhole image at the new size: no point is repeated (an upsampled pixel keeps its source
// pixel's depth on its own ray), so radius neighbourhoods hold as many points as a real
// sensor of that resolution would deliver over the same field of view.

#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace pcl_greenseg::tools {

/// Depth along the optical axis per pixel, row-major (z[v * width + u]); NaN = no depth.
/// u = fx x / z + cx, v = fy y / z + cy, (0, 0) the centre of the top-left pixel.
struct PinholeDepth {
  int width = 0;
  int height = 0;
  float fx = 0.0F, fy = 0.0F, cx = 0.0F, cy = 0.0F;
  std::vector<float> z;
};

/// The depth image of an organized cloud in the camera's optical frame, with intrinsics
/// fitted to its valid points. False with one line in `error` when the cloud is not
/// organized or its points follow no pinhole projection (e.g. it is not in the camera frame).
bool toPinholeDepth(const pcl::PointCloud<pcl::PointXYZL>& camera_cloud, PinholeDepth& depth,
                    std::string& error);

/// Nearest-neighbour resize to width x height over the same field of view: target pixel
/// (u, v) takes source pixel (floor((u + 0.5) W / width), floor((v + 0.5) H / height)).
/// The intrinsics scale with the pixel edges: fx' = fx width / W and
/// cx' = (cx + 0.5) width / W - 0.5 (likewise fy, cy), so every target ray passes through
/// the point of the source image its depth was taken from.
PinholeDepth resizeNearest(const PinholeDepth& depth, int width, int height);

/// The organized cloud of a depth image: (x, y, z) = z ((u - cx) / fx, (v - cy) / fy, 1),
/// NaN where there is no depth; labels 0. Reuses `cloud`'s buffer.
void backProject(const PinholeDepth& depth, pcl::PointCloud<pcl::PointXYZL>& cloud);

}  // namespace pcl_greenseg::tools
