#pragma once

#include <algorithm>
#include <cmath>

#include "pcl_greenseg/organized_projection.h"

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

}  // namespace pcl_greenseg
