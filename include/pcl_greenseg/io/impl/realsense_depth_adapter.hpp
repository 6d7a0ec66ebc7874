#pragma once

#include <cmath>
#include <limits>

#include "pcl_greenseg/io/realsense_depth_adapter.h"

namespace pcl_greenseg {

template <typename PointT, typename ColorFunction>
void RealSenseDepthAdapter::fill(const DepthImage& depth, pcl::PointCloud<PointT>& out,
                                 ColorFunction color) const {
  const std::size_t count = std::size_t{out_width_} * out_height_;
  // Same size, same buffer: std::vector::resize to its own size never reallocates.
  if (out.size() != count) out.resize(count);
  out.width = out_width_;
  out.height = out_height_;
  const std::size_t stride = static_cast<std::size_t>(stride_);
  const std::size_t image_width = depth.width;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Isometry3f pose = extrinsics_.value_or(Eigen::Isometry3f::Identity());
  bool dense = true;
  for (std::size_t j = 0; j < out_height_; ++j) {
    const std::size_t row = j * stride * image_width;  // v = s j
    for (std::size_t i = 0; i < out_width_; ++i) {
      const std::size_t sample = j * out_width_ + i;
      const std::size_t pixel = row + i * stride;  // u = s i
      PointT& point = out[sample];
      color(point, pixel);
      const std::uint16_t value = depth.data[pixel];
      const double z = value * scale_;
      const float ray_x = rays_[2 * sample];
      const float ray_y = rays_[2 * sample + 1];
      if (value == 0 || z < min_depth_ || z > max_depth_ || std::isnan(ray_x)) {
        point.x = point.y = point.z = nan;
        dense = false;
        continue;
      }
      const float zf = static_cast<float>(z);
      const Eigen::Vector3f optical(ray_x * zf, ray_y * zf, zf);
      point.getVector3fMap() = extrinsics_ ? Eigen::Vector3f(pose * optical) : optical;
    }
  }
  out.is_dense = dense;
  const Eigen::Vector3f origin = pose.translation();
  out.sensor_origin_ = Eigen::Vector4f(origin.x(), origin.y(), origin.z(), 1.0F);
  out.sensor_orientation_ = Eigen::Quaternionf(pose.linear());
}

template <typename PointT>
bool RealSenseDepthAdapter::convert(const DepthImage& depth, pcl::PointCloud<PointT>& out,
                                    std::string& error) {
  if (!prepare(depth, nullptr, error)) return false;
  fill(depth, out, [](PointT&, std::size_t) {});
  return true;
}

template <typename PointT>
bool RealSenseDepthAdapter::convert(const DepthImage& depth, const ColorImage& color,
                                    pcl::PointCloud<PointT>& out, std::string& error) {
  if (!prepare(depth, &color, error)) return false;
  const std::uint8_t* rgb = color.rgb.data();
  fill(depth, out, [rgb](PointT& point, std::size_t pixel) {
    point.r = rgb[3 * pixel];
    point.g = rgb[3 * pixel + 1];
    point.b = rgb[3 * pixel + 2];
    point.a = 255;
  });
  return true;
}

}  // namespace pcl_greenseg
