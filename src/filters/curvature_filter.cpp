#include "pcl_greenseg/filters/curvature_filter.h"

#include <pcl/point_types.h>

// NormalPredicateFilter is instantiated in normal_consistency_filter.cpp.
template class pcl_greenseg::CurvatureFilter<pcl::PointXYZL>;
template class pcl_greenseg::CurvatureFilter<pcl::PointXYZRGBL>;
