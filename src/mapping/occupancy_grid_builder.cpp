#include "pcl_greenseg/mapping/impl/occupancy_grid_builder.hpp"

#include <pcl/point_types.h>

template class pcl_greenseg::OccupancyGridBuilder<pcl::PointXYZL>;
template class pcl_greenseg::OccupancyGridBuilder<pcl::PointXYZRGBL>;
