#include "pcl_greenseg/features/organized_projection.h"

#include <cmath>
#include <limits>

#include <pcl/point_types.h>

#include "pcl_greenseg/features/impl/organized_projection.hpp"

namespace pcl_greenseg {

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
template bool OrganizedProjection::estimateCameraPose<pcl::PointXYZL>(
    const pcl::PointCloud<pcl::PointXYZL>&, const pcl::Indices&, Eigen::Isometry3f&);
template bool OrganizedProjection::estimateCameraPose<pcl::PointXYZRGBL>(
    const pcl::PointCloud<pcl::PointXYZRGBL>&, const pcl::Indices&, Eigen::Isometry3f&);

}  // namespace pcl_greenseg
