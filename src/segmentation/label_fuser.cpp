#include "pcl_greenseg/segmentation/impl/label_fuser.hpp"

#include <pcl/point_types.h>

template class pcl_greenseg::LabelFuser<pcl::PointXYZL>;
template class pcl_greenseg::LabelFuser<pcl::PointXYZRGBL>;
