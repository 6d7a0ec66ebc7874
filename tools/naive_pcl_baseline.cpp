#include "naive_pcl_baseline.h"

#include <cmath>

#include <pcl/features/normal_3d.h>
#include <pcl/segmentation/region_growing.h>

namespace pcl_greenseg::tools {

void naiveNormals(const pcl::PointCloud<pcl::PointXYZ>::Ptr& ground,
                  const pcl::search::KdTree<pcl::PointXYZ>::Ptr& tree,
                  const GreenSegParameters& parameters, pcl::PointCloud<pcl::Normal>& normals) {
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
  estimation.setInputCloud(ground);
  estimation.setSearchMethod(tree);
  estimation.setRadiusSearch(parameters.r_neighbors);
  estimation.compute(normals);
}

void naiveRegionGrowing(const pcl::PointCloud<pcl::PointXYZ>::Ptr& ground,
                        const pcl::PointCloud<pcl::Normal>::Ptr& normals,
                        const pcl::search::KdTree<pcl::PointXYZ>::Ptr& tree,
                        const GreenSegParameters& parameters,
                        std::vector<pcl::PointIndices>& clusters) {
  pcl::RegionGrowing<pcl::PointXYZ, pcl::Normal> growing;
  growing.setInputCloud(ground);
  growing.setInputNormals(normals);
  growing.setSearchMethod(tree);
  growing.setNumberOfNeighbours(parameters.n_neighbors);
  growing.setMinClusterSize(1);
  growing.setSmoothnessThreshold(static_cast<float>(std::acos(parameters.rho_min)));
  growing.setCurvatureThreshold(static_cast<float>(parameters.kappa_max));
  clusters.clear();
  growing.extract(clusters);
}

}  // namespace pcl_greenseg::tools
