#pragma once

#include <cstdint>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/types.h>
#include <Eigen/Core>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/segmentation/ground_plane.h"

namespace pcl_greenseg {

/// Eq. 6 for a comparator whose ground set is not the plane band: a point the method called
/// ground is ground; every other point goes by height on `plane` (classifyBase), except that
/// a point inside the h_ground band the method left out is an obstacle (the method saw
/// something there that is not its ground surface, so it is not drivable). Without a plane,
/// classifyBase's base_link z rule.
Label classifyAgainstGroundSet(const Eigen::Vector3f& p, bool in_ground_set,
                               const GroundPlane* plane, float h_ground, float robot_height,
                               HeightReference reference);

/// classifyAgainstGroundSet for every indexed point of `cloud` (non-finite points label 0);
/// `in_ground[i] != 0` marks the method's ground set, `plane` is null when none was found.
/// Points outside the indices are left alone.
template <typename PointT>
void applyGroundSetLabels(pcl::PointCloud<PointT>& cloud, const pcl::Indices& indices,
                          const std::vector<std::uint8_t>& in_ground, const GroundPlane* plane,
                          const GreenSegParameters& parameters) {
  const auto h_ground = static_cast<float>(parameters.max_surface_height);
  const auto robot_height = static_cast<float>(parameters.robot_height);
  for (const auto i : indices) {
    const auto k = static_cast<std::size_t>(i);
    if (k >= cloud.size()) continue;
    const Eigen::Vector3f p = cloud[k].getVector3fMap();
    const bool in_set = k < in_ground.size() && in_ground[k] != 0;
    cloud[k].label =
        p.allFinite() ? toValue(classifyAgainstGroundSet(p, in_set, plane, h_ground, robot_height,
                                                         parameters.height_reference))
                      : toValue(Label::kUnknown);
  }
}

}  // namespace pcl_greenseg
