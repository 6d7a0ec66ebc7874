#pragma once

// The input checks shared by the local surface estimators of this project.

#include <string>

#include <pcl/pcl_base.h>
#include <pcl/pcl_macros.h>
#include <pcl/point_cloud.h>

#include "pcl_greenseg/features/organized_projection.h"

namespace pcl_greenseg {

namespace surface_detail {

/// Takes the input as the search surface (the estimators find their neighbours in the input
/// itself, Eq. 10's P_valid given as surface indices), or says in one PCL_ERROR line why it
/// cannot: another surface was set, the radius is not positive, or — for the organized
/// paths, which pass their projection — the cloud is not organized or has no projection.
template <typename PointT>
bool takeInputAsSurface(const std::string& class_name,
                        const typename pcl::PointCloud<PointT>::ConstPtr& input,
                        typename pcl::PointCloud<PointT>::ConstPtr& surface, bool& fake_surface,
                        double radius, const OrganizedProjection* projection) {
  const auto fail = [&](const char* reason) {
    PCL_ERROR("[pcl_greenseg::%s] %s\n", class_name.c_str(), reason);
    return false;
  };
  if (surface && surface != input)
    return fail("the neighbours come from the input cloud itself: set no other search surface.");
  surface = input;
  fake_surface = true;
  if (projection) {
    const auto& cloud = *input;
    if (cloud.height <= 1 || static_cast<std::size_t>(cloud.width) * cloud.height != cloud.size())
      return fail("the input cloud is not organized.");
    if (!projection->valid()) return fail("no image projection was set.");
  }
  if (!(radius > 0.0)) return fail("the search radius r must be positive.");
  return true;
}

/// Calls visit(i) for every point a sphere may hold: each in-range index of
/// `surface_indices` (Eq. 10's P_valid), or every finite point without them.
template <typename PointT, typename Visit>
void forEachSurfacePoint(const pcl::PointCloud<PointT>& cloud,
                         const pcl::IndicesConstPtr& surface_indices, Visit visit) {
  if (surface_indices) {
    for (const auto i : *surface_indices)
      if (i >= 0 && static_cast<std::size_t>(i) < cloud.size()) visit(static_cast<std::size_t>(i));
  } else {
    for (std::size_t i = 0; i < cloud.size(); ++i)
      if (cloud[i].getVector3fMap().allFinite()) visit(i);
  }
}

}  // namespace surface_detail

}  // namespace pcl_greenseg
