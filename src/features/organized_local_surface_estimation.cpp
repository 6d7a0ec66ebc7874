#include "pcl_greenseg/features/organized_local_surface_estimation.h"

#include <pcl/point_types.h>

#include "pcl_greenseg/features/impl/organized_local_surface_estimation.hpp"

template class pcl_greenseg::OrganizedLocalSurfaceEstimation<pcl::PointXYZL>;
template class pcl_greenseg::OrganizedLocalSurfaceEstimation<pcl::PointXYZRGBL>;
