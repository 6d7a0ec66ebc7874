#include "pcl_greenseg/segmentation/impl/ground_plane_fitter.hpp"

#include <pcl/point_types.h>

namespace pcl_greenseg {

template class GroundPlaneFitter<pcl::PointXYZL>;
template class GroundPlaneFitter<pcl::PointXYZRGBL>;

}  // namespace pcl_greenseg
