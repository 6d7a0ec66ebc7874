#include "pcl_greenseg/features/lattice_local_surface_estimation.h"

#include <pcl/point_types.h>

#include "pcl_greenseg/features/impl/lattice_local_surface_estimation.hpp"

template class pcl_greenseg::LatticeLocalSurfaceEstimation<pcl::PointXYZL>;
template class pcl_greenseg::LatticeLocalSurfaceEstimation<pcl::PointXYZRGBL>;
