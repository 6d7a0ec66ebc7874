#include "pcl_greenseg/features/impl/full_resolution_sphere_refinement.hpp"

#include <pcl/point_types.h>

template class pcl_greenseg::FullResolutionSphereRefinement<pcl::PointXYZL>;
template class pcl_greenseg::FullResolutionSphereRefinement<pcl::PointXYZRGBL>;
