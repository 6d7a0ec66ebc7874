#include "pcl_greenseg/features/box_local_surface_estimation.h"

#include <pcl/point_types.h>

#include "pcl_greenseg/features/impl/box_local_surface_estimation.hpp"

template class pcl_greenseg::BoxLocalSurfaceEstimation<pcl::PointXYZL>;
template class pcl_greenseg::BoxLocalSurfaceEstimation<pcl::PointXYZRGBL>;
