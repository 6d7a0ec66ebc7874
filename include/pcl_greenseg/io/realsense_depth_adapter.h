#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Geometry>

#include "pcl_greenseg/io/camera_intrinsics.h"
#include "pcl_greenseg/io/depth_image_io.h"

namespace pcl_greenseg {

/// Turns 16-bit depth images into organized point clouds, the way the RealSense SDK's
/// rs2::pointcloud / rs2_deproject_pixel_to_point does, without librealsense: pixel (u, v)
/// with depth value D becomes D * depth_scale * intrinsics.ray(u, v) in the optical frame
/// (x right, y down, z forward, metres), or that point mapped by the camera -> base_link
/// extrinsics (Eq. 1), p_base = R p + t.
///
/// The cloud is organized like the image (after the stride): width x height samples, row by
/// row. A sample without a point holds NaN x y z and the cloud is then not dense: depth 0
/// (the sensor's "no data"), a depth outside the range filter, or a pixel whose distortion
/// model has no ray. The sensor pose (sensor_origin_, sensor_orientation_) is the camera's:
/// identity in the optical frame, (t, R) with extrinsics.
///
/// Frame after frame the adapter reuses its precomputed rays (rebuilt only when the
/// intrinsics or the stride change) and the output cloud's buffer (no allocation while the
/// size stays the same), so it can feed GreenSegPipeline at the camera's rate.
class RealSenseDepthAdapter {
 public:
  RealSenseDepthAdapter() = default;
  explicit RealSenseDepthAdapter(const CameraIntrinsics& intrinsics) : intrinsics_(intrinsics) {}

  /// Intrinsics of the full-resolution depth image (checked by convert()).
  void setIntrinsics(const CameraIntrinsics& intrinsics) { intrinsics_ = intrinsics; }
  const CameraIntrinsics& getIntrinsics() const { return intrinsics_; }

  /// Metres per depth unit, overriding intrinsics.depth_scale (TUM: 1 / 5000; NYU, CAPE,
  /// RealSense by default: 0.001). 0 (the default) uses the intrinsics' value.
  void setDepthScale(double metres_per_unit) { depth_scale_override_ = metres_per_unit; }
  /// The scale convert() applies.
  double getDepthScale() const;

  /// The camera-depth range filter of Table 2 (min/max_distance_filtered): points whose
  /// optical z lies outside [min_m, max_m] become NaN. Off by default.
  void setDepthRange(double min_m, double max_m);
  void clearDepthRange();
  double getMinDepth() const { return min_depth_; }
  double getMaxDepth() const { return max_depth_; }

  /// Decimation by an integer stride, as the authors' implementation does by 2: output
  /// sample (i, j) is the input pixel (u, v) = (stride * i, stride * j), the top-left pixel
  /// of each stride x stride block (no averaging, which would blend depths across edges).
  /// The cloud stays organized, ceil(width / stride) x ceil(height / stride). 1 = none.
  void setStride(int stride) { stride_ = stride; }
  int getStride() const { return stride_; }

  /// Intrinsics of the decimated cloud: sample (i, j) sits at u = s i, so
  /// u' = u / s gives fx' = fx / s, fy' = fy / s, cx' = cx / s, cy' = cy / s (distortion
  /// coefficients act on normalized coordinates and stay), the decimated size and the
  /// applied depth scale. With stride 1 (or an invalid stride) the intrinsics as set.
  CameraIntrinsics decimatedIntrinsics() const;

  /// Emit points in base_link rather than the optical frame (Eq. 1).
  void setExtrinsics(const Eigen::Isometry3f& camera_to_base) { extrinsics_ = camera_to_base; }
  void clearExtrinsics() { extrinsics_.reset(); }
  const std::optional<Eigen::Isometry3f>& getExtrinsics() const { return extrinsics_; }

  /// Fills `out` (x y z; other fields untouched) from `depth`. The image must have the
  /// intrinsics' size. False with one line in `error` on an image of another size, invalid
  /// intrinsics, stride < 1, a bad depth scale or range; `out` is then unchanged.
  /// Instantiated for pcl::PointXYZ, PointXYZRGB, PointXYZRGBA (include the impl header
  /// for other types).
  template <typename PointT>
  bool convert(const DepthImage& depth, pcl::PointCloud<PointT>& out, std::string& error);

  /// Same, with rgb from `color`, which must have the depth image's size: the colour of
  /// depth pixel (u, v) is color pixel (u, v), also where there is no depth. That is right
  /// only for a colour image registered to the depth camera (RealSense "aligned to depth",
  /// Kinect registered frames); no registration between different cameras is done here.
  /// Instantiated for pcl::PointXYZRGB and PointXYZRGBA.
  template <typename PointT>
  bool convert(const DepthImage& depth, const ColorImage& color, pcl::PointCloud<PointT>& out,
               std::string& error);

  /// How often the ray table was computed: once per (intrinsics, stride).
  std::uint64_t rayTableBuilds() const { return ray_table_builds_; }

 private:
  /// Checks the settings and the image, and brings the ray table up to date.
  bool prepare(const DepthImage& depth, const ColorImage* color, std::string& error);

  template <typename PointT, typename ColorFunction>
  void fill(const DepthImage& depth, pcl::PointCloud<PointT>& out, ColorFunction color) const;

  CameraIntrinsics intrinsics_;
  double depth_scale_override_ = 0.0;
  double min_depth_ = 0.0;
  double max_depth_ = std::numeric_limits<double>::infinity();
  int stride_ = 1;
  std::optional<Eigen::Isometry3f> extrinsics_;

  // The ray table: (x, y) of ray(s i, s j) per output sample, row-major; z is 1.
  std::vector<float> rays_;
  CameraIntrinsics rays_intrinsics_;  ///< what rays_ was computed for
  int rays_stride_ = 0;               ///< 0: no table yet
  std::uint32_t out_width_ = 0, out_height_ = 0;
  double scale_ = 0.0;  ///< depth scale of the current convert()
  std::uint64_t ray_table_builds_ = 0;
};

}  // namespace pcl_greenseg
