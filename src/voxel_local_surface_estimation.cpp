#include "pcl_greenseg/voxel_local_surface_estimation.h"

#include <pcl/point_types.h>

#include "pcl_greenseg/impl/voxel_local_surface_estimation.hpp"

template class pcl_greenseg::VoxelLocalSurfaceEstimation<pcl::PointXYZL>;
template class pcl_greenseg::VoxelLocalSurfaceEstimation<pcl::PointXYZRGBL>;
