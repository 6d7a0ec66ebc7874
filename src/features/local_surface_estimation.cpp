#include "pcl_greenseg/features/impl/local_surface_estimation.hpp"

#include <pcl/point_types.h>

template class pcl_greenseg::LocalSurfaceEstimation<pcl::PointXYZL>;
template class pcl_greenseg::LocalSurfaceEstimation<pcl::PointXYZRGBL>;
