#include "pcl_greenseg/segmentation/impl/sac_plane_ground_segmentation.hpp"

#include <pcl/point_types.h>

namespace pcl_greenseg {

template class SacPlaneGroundSegmentation<pcl::PointXYZL>;
template class SacPlaneGroundSegmentation<pcl::PointXYZRGBL>;

}  // namespace pcl_greenseg
