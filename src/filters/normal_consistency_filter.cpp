#include "pcl_greenseg/filters/normal_consistency_filter.h"

#include <pcl/point_types.h>

#include "pcl_greenseg/filters/impl/normal_predicate_filter.hpp"

template class pcl_greenseg::NormalPredicateFilter<pcl::PointXYZL>;
template class pcl_greenseg::NormalPredicateFilter<pcl::PointXYZRGBL>;
template class pcl_greenseg::NormalConsistencyFilter<pcl::PointXYZL>;
template class pcl_greenseg::NormalConsistencyFilter<pcl::PointXYZRGBL>;
