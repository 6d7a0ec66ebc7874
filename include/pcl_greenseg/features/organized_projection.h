#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <pcl/point_cloud.h>
#include <pcl/types.h>
#include <Eigen/Geometry>

namespace pcl_greenseg {

/// The pinhole projection of an organized cloud, measured from the cloud itself:
/// u = f_x x / z + c_x and v = f_y y / z + c_y for the camera-frame coordinates of every
/// valid pixel (u, v). The organized fast path uses it to bound, for a point p and a radius
/// r, the image window that holds every point within r of p — conservatively, so that an
/// exact distance test inside the window finds exactly the sphere of Eq. 10.
///
/// Why measure instead of taking intrinsics: PCD files carry no intrinsics, decimated and
/// cropped clouds change them, and the bound must hold for the cloud actually given. The
/// largest reprojection residual found widens every window.
class OrganizedProjection {
 public:
  /// Fits the model to the valid pixels of an organized cloud. `camera_to_cloud` maps the
  /// camera's optical frame to the cloud's frame (identity for a camera-frame cloud).
  /// False (with the reason in `why`) for unorganized clouds, too few points, or residuals
  /// above max_residual_px (not a pinhole image).
  template <typename PointT>
  bool fit(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& valid,
           const Eigen::Isometry3f& camera_to_cloud, std::string* why = nullptr);

  /// The camera's pose in the cloud's frame, measured from the organized cloud itself: the
  /// pinhole projection P = K [R | t] that maps every valid point to its pixel (a DLT on a
  /// fixed stride of the valid points, normalised as Hartley's), taken apart into K and
  /// the rigid pose. For organized clouds already brought out of the camera frame (a
  /// cloud in base_link) whose camera pose nobody stated. False when the points admit no
  /// such projection; fit() with the pose then checks every point.
  template <typename PointT>
  static bool estimateCameraPose(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& valid,
                                 Eigen::Isometry3f& camera_to_cloud);

  /// Half widths (pixels) of the window around p's pixel that contains the projection of
  /// every point q with |q - p| <= radius. p in the cloud's frame. Returns false when the
  /// sphere reaches behind the camera (then the whole image is the window).
  bool window(const Eigen::Vector3f& p, float radius, int& half_u, int& half_v) const {
    return windowInCamera(toCamera(p), radius, half_u, half_v);
  }
  /// The same for p already in the camera frame (c = toCamera(p)).
  bool windowInCamera(const Eigen::Vector3f& c, float radius, int& half_u, int& half_v) const {
    const float nearest = c.z() - radius;
    if (!(nearest > 0.0F)) {
      half_u = half_v = std::numeric_limits<int>::max() / 4;
      return false;
    }
    // For |q - p| <= r: |x_q/z_q - x_p/z_p| = |dx - (x_p/z_p) dz| / z_q
    //   <= r sqrt(1 + (x_p/z_p)^2) / (z_p - r)   (Cauchy-Schwarz, z_q >= z_p - r).
    // Both pixels may be off the model by the residual, hence 2 residuals and one for rounding.
    const float tx = c.x() / c.z(), ty = c.y() / c.z();
    const float slack = 2.0F * residual_ + 1.0F;
    half_u =
        static_cast<int>(std::ceil(fx_ * radius * std::sqrt(1.0F + tx * tx) / nearest + slack));
    half_v =
        static_cast<int>(std::ceil(fy_ * radius * std::sqrt(1.0F + ty * ty) / nearest + slack));
    return true;
  }

  /// Area [m^2] of a surface of unit normal n that the pixel of p covers (p and n in the
  /// cloud's frame): the pixel's solid angle cos^3(alpha) / (f_x f_y) times d^2 / cos(theta),
  /// that is z^3 / (f_x f_y |n . c|) with c = p in the camera frame (d = |c|, alpha the
  /// ray's angle off the optical axis, theta its angle to n). Views more grazing than
  /// |cos(theta)| = 0.05 count as 0.05.
  float pixelFootprint(const Eigen::Vector3f& p, const Eigen::Vector3f& n) const {
    const Eigen::Vector3f c = toCamera(p);
    const float d = c.norm();
    const float n_dot_c = std::max(0.05F * d, std::abs((cloud_to_camera_.linear() * n).dot(c)));
    return c.z() * c.z() * c.z() / (fx_ * fy_ * n_dot_c);
  }
  /// The samples a disk of radius r on that surface holds around p, one per footprint.
  float expectedNeighbours(const Eigen::Vector3f& p, const Eigen::Vector3f& n, float r) const {
    constexpr float kPi = 3.14159265F;
    return kPi * r * r / pixelFootprint(p, n);
  }
  Eigen::Vector3f toCamera(const Eigen::Vector3f& p) const { return cloud_to_camera_ * p; }
  const Eigen::Isometry3f& cloudToCamera() const { return cloud_to_camera_; }

  float fx() const { return fx_; }
  float fy() const { return fy_; }
  float cx() const { return cx_; }
  float cy() const { return cy_; }
  /// Largest |reprojection - pixel| over the valid points, in pixels.
  float residual() const { return residual_; }
  bool valid() const { return valid_; }

  /// A model from known intrinsics (no fit); `residual` still widens the windows.
  void set(float fx, float fy, float cx, float cy, const Eigen::Isometry3f& camera_to_cloud,
           float residual = 0.5F);

  static constexpr float kMaxResidualPx = 1.5F;

 private:
  float fx_ = 0.0F, fy_ = 0.0F, cx_ = 0.0F, cy_ = 0.0F, residual_ = 0.0F;
  Eigen::Isometry3f cloud_to_camera_ = Eigen::Isometry3f::Identity();
  bool valid_ = false;
};

/// The |N_i| Sec. 3.2.1 asks of a point whose sphere can hold `expected` samples, under
/// density_fill (GreenSegParameters): n_neighbors when density_fill is 0, else
/// density_fill * expected, never below half of n_neighbors (a sphere that holds fewer is
/// one or two image rows on the floor, too thin for a normal) nor above n_neighbors.
inline int neededNeighbours(int n_neighbors, float density_fill, float expected) {
  if (!(density_fill > 0.0F)) return n_neighbors;
  const int floor = (n_neighbors + 1) / 2;
  const float wanted = std::ceil(density_fill * expected);
  if (!(wanted < static_cast<float>(n_neighbors))) return n_neighbors;
  return std::max(floor, static_cast<int>(wanted));
}

}  // namespace pcl_greenseg
