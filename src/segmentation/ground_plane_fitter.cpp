#include "pcl_greenseg/segmentation/impl/ground_plane_fitter.hpp"

#include <pcl/point_types.h>

namespace pcl_greenseg {

Label classifyBase(const Eigen::Vector3f& p, const GroundPlane* plane, float h_ground,
                   float robot_height, HeightReference reference) {
  // Eq. 6. The plane's presence stands for |theta| <= theta_max: the fitter only keeps
  // planes inside the horizontal prior.
  if (plane != nullptr) {
    const float delta = plane->signedDistance(p);
    if (std::abs(delta) <= h_ground) return Label::kGround;
    if (reference == HeightReference::kPlane) {
      if (delta > h_ground && delta <= robot_height) return Label::kObstacle;
      if (delta > robot_height) return Label::kAbove;
      return Label::kNoise;  // below the floor: multipath ghosts, reflections
    }
  }
  const float z = p.z();
  if (z > h_ground && z <= robot_height) return Label::kObstacle;
  if (z > robot_height) return Label::kAbove;
  return Label::kNoise;
}

template class GroundPlaneFitter<pcl::PointXYZL>;
template class GroundPlaneFitter<pcl::PointXYZRGBL>;

}  // namespace pcl_greenseg
