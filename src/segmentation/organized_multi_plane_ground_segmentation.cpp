#include "pcl_greenseg/segmentation/impl/organized_multi_plane_ground_segmentation.hpp"

#include <pcl/point_types.h>

namespace pcl_greenseg {

template class OrganizedMultiPlaneGroundSegmentation<pcl::PointXYZL>;
template class OrganizedMultiPlaneGroundSegmentation<pcl::PointXYZRGBL>;

}  // namespace pcl_greenseg
