#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "pcl_greenseg/io/camera_intrinsics.h"

using pcl_greenseg::CameraIntrinsics;
using pcl_greenseg::DistortionModel;

namespace {

/// 640x480 intrinsics.
CameraIntrinsics vga(double fx, double fy, double cx, double cy, DistortionModel model,
                     const std::array<double, 5>& coeffs) {
  CameraIntrinsics k;
  k.width = 640;
  k.height = 480;
  k.fx = fx;
  k.fy = fy;
  k.cx = cx;
  k.cy = cy;
  k.model = model;
  k.coeffs = coeffs;
  return k;
}

/// A D435 colour camera's calibration shape, every coefficient non-zero.
CameraIntrinsics distorted(DistortionModel model) {
  return vga(615.3, 614.9, 324.1, 237.6, model, {-0.055, 0.065, -0.0007, 0.0006, -0.021});
}

/// The Brown-Conrady polynomial P as librealsense writes it (coefficients k1 k2 p1 p2 k3):
/// radial 1 + k1 r^2 + k2 r^4 + k3 r^6 times (x, y), plus the tangential terms.
Eigen::Vector2d polynomial(const CameraIntrinsics& k, const Eigen::Vector2d& p) {
  const double x = p.x(), y = p.y(), r2 = x * x + y * y;
  const auto& c = k.coeffs;
  const double f = 1 + c[0] * r2 + c[1] * r2 * r2 + c[4] * r2 * r2 * r2;
  return {x * f + 2 * c[2] * x * y + c[3] * (r2 + 2 * x * x),
          y * f + 2 * c[3] * x * y + c[2] * (r2 + 2 * y * y)};
}

/// rs2_project_point_to_pixel for a pinhole or a forward Brown-Conrady camera: normalize,
/// distort with P, apply the focal lengths and the principal point.
Eigen::Vector2d projectForward(const CameraIntrinsics& k, const Eigen::Vector3d& point) {
  Eigen::Vector2d p(point.x() / point.z(), point.y() / point.z());
  if (k.model == DistortionModel::kBrownConrady) p = polynomial(k, p);
  return {p.x() * k.fx + k.cx, p.y() * k.fy + k.cy};
}

/// The projection into an inverse Brown-Conrady image: there P maps distorted to undistorted,
/// so projecting needs P^-1. librealsense approximates it by the modified Brown-Conrady
/// formula; for an exact reference the test solves P(d) = p by Newton's method.
Eigen::Vector2d projectInverseModel(const CameraIntrinsics& k, const Eigen::Vector3d& point) {
  const Eigen::Vector2d target(point.x() / point.z(), point.y() / point.z());
  Eigen::Vector2d d = target;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector2d residual = polynomial(k, d) - target;
    if (residual.norm() < 1e-15) break;
    Eigen::Matrix2d jacobian;
    const double h = 1e-7;
    for (int axis = 0; axis < 2; ++axis) {
      Eigen::Vector2d step = d;
      step[axis] += h;
      jacobian.col(axis) = (polynomial(k, step) - polynomial(k, d)) / h;
    }
    d -= jacobian.inverse() * residual;
  }
  return {d.x() * k.fx + k.cx, d.y() * k.fy + k.cy};
}

/// Points in front of the camera over (and a little beyond) the whole field of view.
std::vector<Eigen::Vector3d> viewPoints() {
  std::vector<Eigen::Vector3d> points;
  for (double x = -0.55; x <= 0.55; x += 0.05)
    for (double y = -0.42; y <= 0.42; y += 0.06) points.emplace_back(x * 2.5, y * 2.5, 2.5);
  return points;
}

}  // namespace

TEST(CameraIntrinsics, PinholeRayIsExact) {
  CameraIntrinsics k = distorted(DistortionModel::kNone);
  for (double u : {0.0, 100.5, 331.388, 639.0}) {
    for (double v : {0.0, 242.187, 479.0}) {
      const Eigen::Vector3f ray = k.ray(u, v);
      EXPECT_EQ(ray.x(), static_cast<float>((u - k.cx) / k.fx));
      EXPECT_EQ(ray.y(), static_cast<float>((v - k.cy) / k.fy));
      EXPECT_EQ(ray.z(), 1.0F);
    }
  }
  // The coefficients mean nothing without a model.
  k.coeffs = {0.3, 0.2, 0.1, 0.1, 0.5};
  EXPECT_EQ(k.ray(0.0, 0.0).x(), static_cast<float>(-k.cx / k.fx));
}

TEST(CameraIntrinsics, KnownValuesOfTheInverseModel) {
  // fx = fy = 100, principal point (50, 50), k1 = 0.1 only: pixel (150, 50) is the distorted
  // normalized point (1, 0), r^2 = 1, undistorted to (1.1, 0).
  CameraIntrinsics k;
  k.width = k.height = 101;
  k.fx = k.fy = 100.0;
  k.cx = k.cy = 50.0;
  k.model = DistortionModel::kInverseBrownConrady;
  k.coeffs = {0.1, 0.0, 0.0, 0.0, 0.0};
  EXPECT_FLOAT_EQ(k.ray(150.0, 50.0).x(), 1.1F);
  EXPECT_FLOAT_EQ(k.ray(150.0, 50.0).y(), 0.0F);
  // Tangential: p1 = 0.01 at (1, 1), r^2 = 2: x = 1 + 2 p1, y = 1 + p1 (r^2 + 2).
  k.coeffs = {0.0, 0.0, 0.01, 0.0, 0.0};
  EXPECT_FLOAT_EQ(k.ray(150.0, 150.0).x(), 1.02F);
  EXPECT_FLOAT_EQ(k.ray(150.0, 150.0).y(), 1.04F);
}

TEST(CameraIntrinsics, BrownConradyRoundTrip) {
  const CameraIntrinsics k = distorted(DistortionModel::kBrownConrady);
  double worst_px = 0.0, worst_relative = 0.0;
  for (const Eigen::Vector3d& point : viewPoints()) {
    const Eigen::Vector2d pixel = projectForward(k, point);
    const Eigen::Vector3f ray = k.ray(pixel.x(), pixel.y());
    ASSERT_TRUE(ray.allFinite()) << pixel.transpose();
    const Eigen::Vector3d expected = point / point.z();
    worst_relative =
        std::max(worst_relative, (ray.cast<double>() - expected).norm() / expected.norm());
    const Eigen::Vector2d back = projectForward(k, ray.cast<double>());
    worst_px = std::max(worst_px, (back - pixel).norm());
  }
  EXPECT_LT(worst_px, 1e-4);
  EXPECT_LT(worst_relative, 1e-6);
}

TEST(CameraIntrinsics, InverseBrownConradyRoundTrip) {
  const CameraIntrinsics k = distorted(DistortionModel::kInverseBrownConrady);
  double worst_px = 0.0, worst_relative = 0.0;
  for (const Eigen::Vector3d& point : viewPoints()) {
    const Eigen::Vector2d pixel = projectInverseModel(k, point);
    const Eigen::Vector3f ray = k.ray(pixel.x(), pixel.y());
    const Eigen::Vector3d expected = point / point.z();
    worst_relative =
        std::max(worst_relative, (ray.cast<double>() - expected).norm() / expected.norm());
    worst_px = std::max(worst_px, (projectInverseModel(k, ray.cast<double>()) - pixel).norm());
  }
  EXPECT_LT(worst_px, 1e-4);
  EXPECT_LT(worst_relative, 1e-6);
}

TEST(CameraIntrinsics, FoldedBrownConradyCornersHaveNoRay) {
  // CAPE's IR calibration (k3 = -1.01): beyond r ~ 0.75 the forward polynomial decreases
  // again, so the image corners have no undistorted preimage. Those rays are NaN; every
  // other ray projects back onto its pixel.
  const CameraIntrinsics k =
      vga(575.92685448804468, 576.40791601093247, 315.15026356388171, 230.58580662101753,
          DistortionModel::kBrownConrady,
          {-4.5096285298902479e-02, 2.3953450975051985e-01, -9.5873062860576726e-03,
           -2.9427017385906013e-03, -1.0147872415919272e+00});
  EXPECT_FALSE(k.ray(0.0, 0.0).allFinite());
  EXPECT_FALSE(k.ray(639.0, 479.0).allFinite());
  std::size_t valid = 0;
  for (int v = 0; v < 480; v += 8) {
    for (int u = 0; u < 640; u += 8) {
      const Eigen::Vector3f ray = k.ray(u, v);
      if (!ray.allFinite()) continue;
      ++valid;
      EXPECT_LT((projectForward(k, ray.cast<double>()) - Eigen::Vector2d(u, v)).norm(), 1e-3);
    }
  }
  EXPECT_GT(valid, 60U * 80U * 9 / 10);  // only the corners are lost
}

TEST(CameraIntrinsics, ModelNames) {
  DistortionModel model = DistortionModel::kNone;
  for (DistortionModel m : {DistortionModel::kNone, DistortionModel::kBrownConrady,
                            DistortionModel::kInverseBrownConrady}) {
    ASSERT_TRUE(pcl_greenseg::fromString(pcl_greenseg::toString(m), model));
    EXPECT_EQ(model, m);
  }
  const std::pair<const char*, DistortionModel> names[] = {
      {"Brown Conrady", DistortionModel::kBrownConrady},
      {"plumb_bob", DistortionModel::kBrownConrady},
      {"Inverse Brown Conrady", DistortionModel::kInverseBrownConrady},
      {"modified_brown_conrady", DistortionModel::kInverseBrownConrady},
      {"", DistortionModel::kNone},
      {"None", DistortionModel::kNone}};
  for (const auto& [name, expected] : names) {
    ASSERT_TRUE(pcl_greenseg::fromString(name, model)) << name;
    EXPECT_EQ(model, expected) << name;
  }
  EXPECT_FALSE(pcl_greenseg::fromString("equidistant", model));
  EXPECT_FALSE(pcl_greenseg::fromString("rational_polynomial", model));
}

TEST(CameraIntrinsics, Validate) {
  const CameraIntrinsics good = distorted(DistortionModel::kBrownConrady);
  EXPECT_EQ(good.validate(), "");
  EXPECT_NE(CameraIntrinsics{}.validate(), "");  // no size, no focal length
  const auto invalid = [&good](auto change) {
    CameraIntrinsics k = good;
    change(k);
    const std::string message = k.validate();
    EXPECT_NE(message, "");
    EXPECT_EQ(message.find('\n'), std::string::npos);
    return message;
  };
  EXPECT_NE(invalid([](CameraIntrinsics& k) { k.width = 0; }).find("size"), std::string::npos);
  invalid([](CameraIntrinsics& k) { k.height = 70000; });
  EXPECT_NE(invalid([](CameraIntrinsics& k) { k.fx = -1.0; }).find("fx"), std::string::npos);
  invalid([](CameraIntrinsics& k) { k.fy = std::numeric_limits<double>::infinity(); });
  invalid([](CameraIntrinsics& k) { k.cx = std::numeric_limits<double>::quiet_NaN(); });
  invalid([](CameraIntrinsics& k) { k.coeffs[4] = std::numeric_limits<double>::quiet_NaN(); });
  EXPECT_NE(invalid([](CameraIntrinsics& k) { k.depth_scale = 0.0; }).find("depth_scale"),
            std::string::npos);
}
