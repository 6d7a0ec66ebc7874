#include "pcl_greenseg/io/realsense_depth_adapter.h"

#include <cmath>
#include <sstream>

#include "pcl_greenseg/io/impl/realsense_depth_adapter.hpp"

namespace pcl_greenseg {

namespace {

/// What the ray table depends on: everything but the depth scale.
bool sameGeometry(const CameraIntrinsics& a, const CameraIntrinsics& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy && a.model == b.model && a.coeffs == b.coeffs;
}

std::uint32_t decimated(std::uint32_t size, int stride) {
  const auto s = static_cast<std::uint32_t>(stride);
  return (size + s - 1) / s;  // samples at 0, s, 2s, ... < size
}

std::string sizeText(std::uint32_t width, std::uint32_t height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

}  // namespace

double RealSenseDepthAdapter::getDepthScale() const {
  return depth_scale_override_ != 0.0 ? depth_scale_override_ : intrinsics_.depth_scale;
}

void RealSenseDepthAdapter::setDepthRange(double min_m, double max_m) {
  min_depth_ = min_m;
  max_depth_ = max_m;
}

void RealSenseDepthAdapter::clearDepthRange() {
  min_depth_ = 0.0;
  max_depth_ = std::numeric_limits<double>::infinity();
}

CameraIntrinsics RealSenseDepthAdapter::decimatedIntrinsics() const {
  CameraIntrinsics out = intrinsics_;
  out.depth_scale = getDepthScale();
  if (stride_ <= 1) return out;
  const double s = stride_;
  out.width = decimated(intrinsics_.width, stride_);
  out.height = decimated(intrinsics_.height, stride_);
  out.fx = intrinsics_.fx / s;
  out.fy = intrinsics_.fy / s;
  out.cx = intrinsics_.cx / s;
  out.cy = intrinsics_.cy / s;
  return out;
}

bool RealSenseDepthAdapter::prepare(const DepthImage& depth, const ColorImage* color,
                                    std::string& error) {
  const std::string invalid = intrinsics_.validate();
  if (!invalid.empty()) {
    error = "invalid intrinsics: " + invalid;
    return false;
  }
  if (stride_ < 1) {
    error = "stride " + std::to_string(stride_) + " must be at least 1";
    return false;
  }
  const double scale = getDepthScale();
  if (!std::isfinite(scale) || scale <= 0.0) {
    std::ostringstream message;
    message << "depth scale " << scale << " must be finite and positive [m per unit]";
    error = message.str();
    return false;
  }
  if (std::isnan(min_depth_) || std::isnan(max_depth_) || min_depth_ < 0.0 ||
      max_depth_ < min_depth_) {
    std::ostringstream message;
    message << "depth range [" << min_depth_ << ", " << max_depth_
            << "] must satisfy 0 <= min <= max";
    error = message.str();
    return false;
  }
  if (depth.width != intrinsics_.width || depth.height != intrinsics_.height) {
    error = "depth image " + sizeText(depth.width, depth.height) + " does not match the " +
            sizeText(intrinsics_.width, intrinsics_.height) + " of the intrinsics";
    return false;
  }
  if (depth.data.size() != std::size_t{depth.width} * depth.height) {
    error = "depth image " + sizeText(depth.width, depth.height) + " holds " +
            std::to_string(depth.data.size()) + " values";
    return false;
  }
  if (color != nullptr && (color->width != depth.width || color->height != depth.height ||
                           color->rgb.size() != std::size_t{color->width} * color->height * 3)) {
    error = "colour image " + sizeText(color->width, color->height) +
            " does not match the depth image " + sizeText(depth.width, depth.height) +
            " (no registration between cameras is done)";
    return false;
  }
  scale_ = scale;
  if (rays_stride_ == stride_ && sameGeometry(rays_intrinsics_, intrinsics_)) return true;

  // The ray of every output sample, once per intrinsics and stride: the distortion inversion
  // (10 iterations for Brown-Conrady) costs far more than the per-frame multiply.
  out_width_ = decimated(intrinsics_.width, stride_);
  out_height_ = decimated(intrinsics_.height, stride_);
  rays_.resize(std::size_t{out_width_} * out_height_ * 2);
  for (std::uint32_t j = 0; j < out_height_; ++j) {
    for (std::uint32_t i = 0; i < out_width_; ++i) {
      const Eigen::Vector3f ray =
          intrinsics_.ray(static_cast<double>(i) * stride_, static_cast<double>(j) * stride_);
      const std::size_t sample = std::size_t{j} * out_width_ + i;
      rays_[2 * sample] = ray.x();
      rays_[2 * sample + 1] = ray.y();
    }
  }
  rays_intrinsics_ = intrinsics_;
  rays_stride_ = stride_;
  ++ray_table_builds_;
  return true;
}

template bool RealSenseDepthAdapter::convert<pcl::PointXYZ>(const DepthImage&,
                                                            pcl::PointCloud<pcl::PointXYZ>&,
                                                            std::string&);
template bool RealSenseDepthAdapter::convert<pcl::PointXYZRGB>(const DepthImage&,
                                                               pcl::PointCloud<pcl::PointXYZRGB>&,
                                                               std::string&);
template bool RealSenseDepthAdapter::convert<pcl::PointXYZRGBA>(const DepthImage&,
                                                                pcl::PointCloud<pcl::PointXYZRGBA>&,
                                                                std::string&);
template bool RealSenseDepthAdapter::convert<pcl::PointXYZRGB>(const DepthImage&, const ColorImage&,
                                                               pcl::PointCloud<pcl::PointXYZRGB>&,
                                                               std::string&);
template bool RealSenseDepthAdapter::convert<pcl::PointXYZRGBA>(const DepthImage&,
                                                                const ColorImage&,
                                                                pcl::PointCloud<pcl::PointXYZRGBA>&,
                                                                std::string&);

}  // namespace pcl_greenseg
