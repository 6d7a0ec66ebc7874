#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Core>

namespace pcl_greenseg {

/// Lens models as librealsense names them (rs2_distortion). Coefficients k1 k2 p1 p2 k3.
enum class DistortionModel {
  kNone,                 ///< pinhole
  kBrownConrady,         ///< forward Brown-Conrady (RS2_DISTORTION_BROWN_CONRADY)
  kInverseBrownConrady,  ///< inverse Brown-Conrady (RS2_DISTORTION_INVERSE_BROWN_CONRADY)
};

std::string toString(DistortionModel model);
bool fromString(const std::string& text, DistortionModel& out);

/// Intrinsics of a depth image: pixel (u, v) with depth value D deprojects to the optical
/// frame point depth_scale * D * ray(u, v) (x right, y down, z forward).
struct CameraIntrinsics {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  double fx = 0.0, fy = 0.0;  ///< focal lengths [px]
  double cx = 0.0, cy = 0.0;  ///< principal point [px], (0, 0) = centre of the top-left pixel
  DistortionModel model = DistortionModel::kNone;
  std::array<double, 5> coeffs{};  ///< k1 k2 p1 p2 k3
  double depth_scale = 0.001;      ///< metres per depth unit (RealSense "Depth Units")

  /// Empty when usable; else one line naming the offending value.
  std::string validate() const;

  /// The ray (x, y, 1) of pixel (u, v), undistorted as librealsense's
  /// rs2_deproject_pixel_to_point does for this model. NaN where the model has no ray that
  /// projects back onto the pixel (a Brown-Conrady polynomial that folds over in the corners).
  Eigen::Vector3f ray(double u, double v) const;
};

}  // namespace pcl_greenseg
