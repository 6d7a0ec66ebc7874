#include "pcl_greenseg/filters/impl/range_filter.hpp"

#include <pcl/point_types.h>

template class pcl_greenseg::RangeFilter<pcl::PointXYZL>;
template class pcl_greenseg::RangeFilter<pcl::PointXYZRGBL>;
