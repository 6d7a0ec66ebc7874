#include "pcl_greenseg/features/halo_surface_refinement.h"

#include <pcl/point_types.h>

#include "pcl_greenseg/features/impl/halo_surface_refinement.hpp"

template class pcl_greenseg::HaloSurfaceRefinement<pcl::PointXYZL>;
template class pcl_greenseg::HaloSurfaceRefinement<pcl::PointXYZRGBL>;
