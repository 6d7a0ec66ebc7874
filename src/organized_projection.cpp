#include "pcl_greenseg/organized_projection.h"

#include <cmath>
#include <limits>

#include <pcl/point_types.h>

#include "pcl_greenseg/impl/organized_projection.hpp"

namespace pcl_greenseg {

bool OrganizedProjection::window(const Eigen::Vector3f& p, float radius, int& half_u,
                                 int& half_v) const {
  const Eigen::Vector3f c = toCamera(p);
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
  half_u = static_cast<int>(std::ceil(fx_ * radius * std::sqrt(1.0F + tx * tx) / nearest + slack));
  half_v = static_cast<int>(std::ceil(fy_ * radius * std::sqrt(1.0F + ty * ty) / nearest + slack));
  return true;
}

void OrganizedProjection::set(float fx, float fy, float cx, float cy,
                              const Eigen::Isometry3f& camera_to_cloud, float residual) {
  fx_ = fx, fy_ = fy, cx_ = cx, cy_ = cy, residual_ = residual;
  cloud_to_camera_ = camera_to_cloud.inverse();
  valid_ = fx > 0.0F && fy > 0.0F;
}

template bool OrganizedProjection::fit<pcl::PointXYZL>(const pcl::PointCloud<pcl::PointXYZL>&,
                                                       const pcl::Indices&,
                                                       const Eigen::Isometry3f&, std::string*);
template bool OrganizedProjection::fit<pcl::PointXYZRGBL>(const pcl::PointCloud<pcl::PointXYZRGBL>&,
                                                          const pcl::Indices&,
                                                          const Eigen::Isometry3f&, std::string*);

}  // namespace pcl_greenseg
