#include "pcl_greenseg/features/voxel_local_surface_estimation.h"

#include <pcl/point_types.h>

#include "pcl_greenseg/features/impl/voxel_local_surface_estimation.hpp"

template class pcl_greenseg::VoxelLocalSurfaceEstimation<pcl::PointXYZL>;
template class pcl_greenseg::VoxelLocalSurfaceEstimation<pcl::PointXYZRGBL>;
