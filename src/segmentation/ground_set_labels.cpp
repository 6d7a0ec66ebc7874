#include "pcl_greenseg/segmentation/ground_set_labels.h"

#include "pcl_greenseg/segmentation/ground_plane_fitter.h"

namespace pcl_greenseg {

Label classifyAgainstGroundSet(const Eigen::Vector3f& p, bool in_ground_set,
                               const GroundPlane* plane, float h_ground, float robot_height,
                               HeightReference reference) {
  if (plane != nullptr && in_ground_set) return Label::kGround;
  const Label label = classifyBase(p, plane, h_ground, robot_height, reference);
  // Only the method's own ground set is drivable; the band alone is Eq. 6, not the method.
  return label == Label::kGround ? Label::kObstacle : label;
}

}  // namespace pcl_greenseg
