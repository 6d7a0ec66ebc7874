#include "pcl_greenseg/segmentation/voxel_seeded_region_growing.h"

#include <pcl/point_types.h>

#include "pcl_greenseg/segmentation/impl/voxel_seeded_region_growing.hpp"

template class pcl_greenseg::VoxelSeededRegionGrowing<pcl::PointXYZL>;
template class pcl_greenseg::VoxelSeededRegionGrowing<pcl::PointXYZRGBL>;
