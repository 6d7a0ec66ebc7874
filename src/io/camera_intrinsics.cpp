#include "pcl_greenseg/io/camera_intrinsics.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

namespace pcl_greenseg {

namespace {

/// Image sizes beyond 16 bits per axis are no depth camera; the image readers share the bound.
constexpr std::uint32_t kMaxDimension = 65535;

/// librealsense runs its Brown-Conrady inversion for a fixed 10 iterations ("determined
/// empirically"); that converges to ~1e-10 px for every real RealSense or Kinect calibration
/// tried here, so we keep the count and add only the convergence check below.
constexpr int kBrownConradyIterations = 10;

/// A pixel whose undistorted ray does not project back onto it within this many pixels has no
/// preimage: the calibrated polynomial folds over there (it happens in the corners of
/// calibrations with a large negative k3, e.g. CAPE's IR camera).
constexpr double kMaxReprojectionErrorPx = 1e-3;

/// The radial factor of Brown-Conrady, 1 + k1 r^2 + k2 r^4 + k3 r^6 (coefficient order
/// k1 k2 p1 p2 k3, as rs2_intrinsics::coeffs and OpenCV store them).
double radialFactor(const std::array<double, 5>& k, double r2) {
  return 1.0 + ((k[4] * r2 + k[1]) * r2 + k[0]) * r2;
}

/// The tangential terms of Brown-Conrady at (x, y):
///   dx = 2 p1 x y + p2 (r^2 + 2 x^2),  dy = 2 p2 x y + p1 (r^2 + 2 y^2).
void tangential(const std::array<double, 5>& k, double x, double y, double& dx, double& dy) {
  const double r2 = x * x + y * y;
  dx = 2.0 * k[2] * x * y + k[3] * (r2 + 2.0 * x * x);
  dy = 2.0 * k[3] * x * y + k[2] * (r2 + 2.0 * y * y);
}

/// The full polynomial P(x, y) = radial(r^2) (x, y) + tangential(x, y). For
/// RS2_DISTORTION_BROWN_CONRADY (rs2_project_point_to_pixel) P maps an undistorted normalized
/// point to the distorted one; for RS2_DISTORTION_INVERSE_BROWN_CONRADY
/// (rs2_deproject_pixel_to_point) the same P maps distorted to undistorted.
void polynomial(const std::array<double, 5>& k, double x, double y, double& px, double& py) {
  const double f = radialFactor(k, x * x + y * y);
  double dx = 0.0, dy = 0.0;
  tangential(k, x, y, dx, dy);
  px = x * f + dx;
  py = y * f + dy;
}

std::string normalizedName(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == ' ' || c == '-') c = '_';
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

}  // namespace

std::string toString(DistortionModel model) {
  switch (model) {
    case DistortionModel::kNone:
      return "none";
    case DistortionModel::kBrownConrady:
      return "brown_conrady";
    case DistortionModel::kInverseBrownConrady:
      return "inverse_brown_conrady";
  }
  return "none";
}

bool fromString(const std::string& text, DistortionModel& out) {
  // Accepts our names, librealsense's rs2_distortion_to_string() names ("Brown Conrady",
  // "Inverse Brown Conrady", which its .bag camera_info messages carry) and ROS's plumb_bob
  // (OpenCV's model, the forward Brown-Conrady).
  const std::string name = normalizedName(text);
  if (name.empty() || name == "none") {
    out = DistortionModel::kNone;
  } else if (name == "brown_conrady" || name == "plumb_bob") {
    out = DistortionModel::kBrownConrady;
  } else if (name == "inverse_brown_conrady" || name == "modified_brown_conrady") {
    // librealsense cannot deproject a modified Brown-Conrady image (an assert in
    // rs2_deproject_pixel_to_point) and projects both models with the same formula; the
    // depth streams that report it are deprojected as inverse Brown-Conrady.
    out = DistortionModel::kInverseBrownConrady;
  } else {
    return false;
  }
  return true;
}

std::string CameraIntrinsics::validate() const {
  std::ostringstream message;
  const auto positive = [](double value) { return std::isfinite(value) && value > 0.0; };
  if (width == 0 || height == 0 || width > kMaxDimension || height > kMaxDimension) {
    message << "image size " << width << "x" << height << " must be 1 to " << kMaxDimension
            << " pixels per side";
  } else if (!positive(fx) || !positive(fy)) {
    message << "focal lengths fx = " << fx << ", fy = " << fy << " must be finite and positive";
  } else if (!std::isfinite(cx) || !std::isfinite(cy)) {
    message << "principal point cx = " << cx << ", cy = " << cy << " must be finite";
  } else if (!std::all_of(coeffs.begin(), coeffs.end(),
                          [](double c) { return std::isfinite(c); })) {
    message << "distortion coefficients must be finite";
  } else if (!positive(depth_scale)) {
    message << "depth_scale = " << depth_scale << " must be finite and positive [m per unit]";
  }
  return message.str();
}

Eigen::Vector3f CameraIntrinsics::ray(double u, double v) const {
  // Pinhole: the normalized image point of pixel (u, v).
  const double xd = (u - cx) / fx;
  const double yd = (v - cy) / fy;
  double x = xd, y = yd;
  switch (model) {
    case DistortionModel::kNone:
      break;
    case DistortionModel::kInverseBrownConrady:
      // rs2_deproject_pixel_to_point, RS2_DISTORTION_INVERSE_BROWN_CONRADY: the calibration
      // maps distorted to undistorted in closed form, (x, y) = P(xd, yd). (A later rsutil.h
      // revision iterates here instead; the closed form is the long-standing SDK behaviour.)
      polynomial(coeffs, xd, yd, x, y);
      break;
    case DistortionModel::kBrownConrady: {
      // rs2_deproject_pixel_to_point, RS2_DISTORTION_BROWN_CONRADY: solve P(x, y) = (xd, yd)
      // for the forward model by the fixed point
      //   (x, y) <- ((xd, yd) - tangential(x, y)) / radial(r^2),  starting at (xd, yd),
      // which converges when the distortion is moderate (the undistortPoints scheme of OpenCV).
      for (int i = 0; i < kBrownConradyIterations; ++i) {
        double dx = 0.0, dy = 0.0;
        tangential(coeffs, x, y, dx, dy);
        const double inverse_radial = 1.0 / radialFactor(coeffs, x * x + y * y);
        x = (xd - dx) * inverse_radial;
        y = (yd - dy) * inverse_radial;
      }
      // librealsense returns whatever the iteration reached; where the polynomial folds over
      // no ray reproduces the pixel, and a wrong point is worse than no point.
      double px = 0.0, py = 0.0;
      polynomial(coeffs, x, y, px, py);
      const double error_px = std::hypot((px - xd) * fx, (py - yd) * fy);
      if (!(error_px <= kMaxReprojectionErrorPx)) {
        const float nan = std::numeric_limits<float>::quiet_NaN();
        return Eigen::Vector3f(nan, nan, nan);
      }
      break;
    }
  }
  return Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), 1.0F);
}

}  // namespace pcl_greenseg
