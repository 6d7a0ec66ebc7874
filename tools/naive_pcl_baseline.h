#pragma once

#include <vector>

#include <pcl/PointIndices.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include "pcl_greenseg/common/parameters.h"

namespace pcl_greenseg::tools {

/// The naive PCL composition issue 4 measures against, in two steps so that each can be
/// timed: pcl::NormalEstimation with radius r (Table 2) on a kd-tree over the base ground,
/// then pcl::RegionGrowing with n_neighbors neighbours, smoothness acos(rho_min) and
/// curvature kappa_max. Single-threaded.
void naiveNormals(const pcl::PointCloud<pcl::PointXYZ>::Ptr& ground,
                  const pcl::search::KdTree<pcl::PointXYZ>::Ptr& tree,
                  const GreenSegParameters& parameters, pcl::PointCloud<pcl::Normal>& normals);

void naiveRegionGrowing(const pcl::PointCloud<pcl::PointXYZ>::Ptr& ground,
                        const pcl::PointCloud<pcl::Normal>::Ptr& normals,
                        const pcl::search::KdTree<pcl::PointXYZ>::Ptr& tree,
                        const GreenSegParameters& parameters,
                        std::vector<pcl::PointIndices>& clusters);

}  // namespace pcl_greenseg::tools
