#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "pcl_greenseg/features/organized_projection.h"

namespace pcl_greenseg {

template <typename PointT>
bool OrganizedProjection::fit(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& valid,
                              const Eigen::Isometry3f& camera_to_cloud, std::string* why) {
  valid_ = false;
  const auto fail = [why](const char* reason) {
    if (why) *why = reason;
    return false;
  };
  if (cloud.height <= 1 || cloud.width <= 1) return fail("the cloud is not organized");
  cloud_to_camera_ = camera_to_cloud.inverse();
  const auto width = static_cast<pcl::index_t>(cloud.width);

  // Two independent 1-D least-squares lines, u against x/z and v against y/z, on a fixed
  // stride of the valid points (the fit needs few; the residual check below sees them all).
  const std::size_t stride = std::max<std::size_t>(1, valid.size() / 4096);
  double su = 0, sa = 0, saa = 0, sau = 0, sv = 0, sb = 0, sbb = 0, sbv = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < valid.size(); k += stride) {
    const pcl::index_t i = valid[k];
    const Eigen::Vector3f c = toCamera(cloud[i].getVector3fMap());
    if (!(c.z() > 0.0F)) continue;
    const double a = c.x() / c.z(), b = c.y() / c.z();
    const auto row = i / width;  // the pixel grid: integer division on purpose
    const double u = static_cast<double>(i % width), v = static_cast<double>(row);
    su += u, sa += a, saa += a * a, sau += a * u;
    sv += v, sb += b, sbb += b * b, sbv += b * v;
    ++n;
  }
  if (n < 16) return fail("fewer than 16 valid points in front of the camera");
  const double dn = static_cast<double>(n);
  const double det_a = dn * saa - sa * sa, det_b = dn * sbb - sb * sb;
  if (!(std::abs(det_a) > 1e-12 * dn * dn && std::abs(det_b) > 1e-12 * dn * dn))
    return fail("the valid points span no image area");
  fx_ = static_cast<float>((dn * sau - sa * su) / det_a);
  cx_ = static_cast<float>((su - fx_ * sa) / dn);
  fy_ = static_cast<float>((dn * sbv - sb * sv) / det_b);
  cy_ = static_cast<float>((sv - fy_ * sb) / dn);
  if (!(fx_ > 0.0F && fy_ > 0.0F)) return fail("the pixel grid is mirrored against the points");

  float worst = 0.0F;
  for (const pcl::index_t i : valid) {
    const Eigen::Vector3f c = toCamera(cloud[i].getVector3fMap());
    if (!(c.z() > 0.0F)) return fail("a valid point lies behind the camera");
    const float du = fx_ * c.x() / c.z() + cx_ - static_cast<float>(i % width);
    const auto row = i / width;
    const float dv = fy_ * c.y() / c.z() + cy_ - static_cast<float>(row);
    worst = std::max(worst, std::max(std::abs(du), std::abs(dv)));
  }
  residual_ = worst;
  if (!(worst <= kMaxResidualPx)) return fail("the points do not follow one pinhole projection");
  valid_ = true;
  return true;
}

template <typename PointT>
bool OrganizedProjection::estimateCameraPose(const pcl::PointCloud<PointT>& cloud,
                                             const pcl::Indices& valid,
                                             Eigen::Isometry3f& camera_to_cloud) {
  if (cloud.height <= 1 || cloud.width <= 1 || valid.size() < 16) return false;
  const auto width = static_cast<pcl::index_t>(cloud.width);
  const auto pixelOf = [width](pcl::index_t i) {
    const pcl::index_t row = i / width;  // the pixel grid: integer division on purpose
    return Eigen::Vector2d(static_cast<double>(i % width), static_cast<double>(row));
  };
  const std::size_t stride = std::max<std::size_t>(1, valid.size() / 4096);
  // Hartley normalisation: points and pixels centred and scaled to unit spread, so that
  // the 12 x 12 normal equations are well conditioned.
  Eigen::Vector3d mean_x = Eigen::Vector3d::Zero();
  Eigen::Vector2d mean_u = Eigen::Vector2d::Zero();
  std::size_t n = 0;
  for (std::size_t k = 0; k < valid.size(); k += stride) {
    const pcl::index_t i = valid[k];
    mean_x += cloud[i].getVector3fMap().template cast<double>();
    mean_u += pixelOf(i);
    ++n;
  }
  mean_x /= static_cast<double>(n);
  mean_u /= static_cast<double>(n);
  double spread_x = 0.0, spread_u = 0.0;
  for (std::size_t k = 0; k < valid.size(); k += stride) {
    const pcl::index_t i = valid[k];
    spread_x += (cloud[i].getVector3fMap().template cast<double>() - mean_x).norm();
    spread_u += (pixelOf(i) - mean_u).norm();
  }
  if (!(spread_x > 0.0 && spread_u > 0.0)) return false;
  const double sx = std::sqrt(3.0) * static_cast<double>(n) / spread_x;
  const double su = std::sqrt(2.0) * static_cast<double>(n) / spread_u;
  Eigen::Matrix<double, 12, 12> normal = Eigen::Matrix<double, 12, 12>::Zero();
  for (std::size_t k = 0; k < valid.size(); k += stride) {
    const pcl::index_t i = valid[k];
    const Eigen::Vector3d x = (cloud[i].getVector3fMap().template cast<double>() - mean_x) * sx;
    const Eigen::Vector2d u = (pixelOf(i) - mean_u) * su;
    Eigen::Matrix<double, 12, 1> a, b;
    a << x, 1.0, 0.0, 0.0, 0.0, 0.0, -u.x() * x, -u.x();
    b << 0.0, 0.0, 0.0, 0.0, x, 1.0, -u.y() * x, -u.y();
    normal.noalias() += a * a.transpose() + b * b.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> solver(normal);
  if (solver.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, 12, 1> p = solver.eigenvectors().col(0);
  Eigen::Matrix<double, 3, 4> projection;
  projection << p.segment<4>(0).transpose(), p.segment<4>(4).transpose(),
      p.segment<4>(8).transpose();
  // Undo the normalisation: P = T_u^-1 P_n T_x.
  Eigen::Matrix3d t_u_inv = Eigen::Matrix3d::Identity();
  t_u_inv(0, 0) = t_u_inv(1, 1) = 1.0 / su;
  t_u_inv.block<2, 1>(0, 2) = mean_u;
  Eigen::Matrix4d t_x = Eigen::Matrix4d::Identity();
  t_x.block<3, 3>(0, 0) *= sx;
  t_x.block<3, 1>(0, 3) = -sx * mean_x;
  projection = t_u_inv * projection * t_x;
  Eigen::Matrix3d m = projection.leftCols<3>();
  Eigen::Vector3d m4 = projection.col(3);
  if (m.determinant() < 0.0) {  // P is known up to scale, sign included
    m = -m;
    m4 = -m4;
  }
  if (!(std::abs(m.determinant()) > 0.0)) return false;
  // RQ decomposition M = K R (K upper triangular, positive diagonal; R a rotation), from
  // the QR decomposition of the row-reversed transpose.
  Eigen::Matrix3d flip = Eigen::Matrix3d::Zero();
  flip(0, 2) = flip(1, 1) = flip(2, 0) = 1.0;
  const Eigen::HouseholderQR<Eigen::Matrix3d> qr((flip * m).transpose());
  const Eigen::Matrix3d q = qr.householderQ();
  const Eigen::Matrix3d upper = qr.matrixQR().triangularView<Eigen::Upper>();
  Eigen::Matrix3d k = flip * upper.transpose() * flip;
  Eigen::Matrix3d rotation = flip * q.transpose();
  const Eigen::Vector3d signs(k(0, 0) < 0.0 ? -1.0 : 1.0, k(1, 1) < 0.0 ? -1.0 : 1.0,
                              k(2, 2) < 0.0 ? -1.0 : 1.0);
  k = k * signs.asDiagonal();
  rotation = signs.asDiagonal() * rotation;
  if (!(rotation.determinant() > 0.0)) return false;
  const Eigen::Vector3d centre = -m.inverse() * m4;
  if (!centre.allFinite()) return false;
  camera_to_cloud = Eigen::Isometry3f::Identity();
  camera_to_cloud.linear() = rotation.transpose().cast<float>();  // R maps cloud to camera
  camera_to_cloud.translation() = centre.cast<float>();
  return true;
}

}  // namespace pcl_greenseg
