#include "pcl_greenseg/segmentation/organized_seeded_region_growing.h"

#include <pcl/point_types.h>

#include "pcl_greenseg/segmentation/impl/organized_seeded_region_growing.hpp"

template class pcl_greenseg::OrganizedSeededRegionGrowing<pcl::PointXYZL>;
template class pcl_greenseg::OrganizedSeededRegionGrowing<pcl::PointXYZRGBL>;
