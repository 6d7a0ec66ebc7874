#include "pcl_greenseg/segmentation/impl/label_upsampler.hpp"

#include <pcl/point_types.h>

template class pcl_greenseg::LabelUpsampler<pcl::PointXYZL>;
template class pcl_greenseg::LabelUpsampler<pcl::PointXYZRGBL>;
