#include "pcl_greenseg/segmentation/impl/seeded_region_growing.hpp"

#include <pcl/point_types.h>

template class pcl_greenseg::SeededRegionGrowing<pcl::PointXYZL>;
template class pcl_greenseg::SeededRegionGrowing<pcl::PointXYZRGBL>;
