#pragma once

#include <cmath>

#include <pcl/PointIndices.h>
#include <pcl/pcl_base.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/segmentation/ground_plane.h"
#include "pcl_greenseg/segmentation/plane_components.h"

namespace pcl_greenseg {

/// sqrt(x^2 + y^2) in base_link: the distance to the robot of Eq. 17.
template <typename PointT>
float distanceToRobot(const PointT& p) {
  return std::sqrt(p.x * p.x + p.y * p.y);
}

/// Eq. 17 over `indices`: the point closest to the robot, the first of equally close ones
/// (-1 for no indices); its distance goes to `distance`.
template <typename PointT>
pcl::index_t closestToRobot(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& indices,
                            float* distance = nullptr) {
  pcl::index_t best = -1;
  float best_distance = 0.0F;
  for (const auto i : indices) {
    const float d = distanceToRobot(cloud[i]);
    if (best < 0 || d < best_distance) {
      best = i;
      best_distance = d;
    }
  }
  if (distance) *distance = best_distance;
  return best;
}

/// Seeded region growing of Eqs. 17-19 over the candidate ground (the indices: P_ground^kappa).
/// A candidate joins the region when |delta_j| <= h_ground, rho_j >= rho_min and some region
/// member lies within r_g (Eq. 18). The region is therefore the connected component (under
/// r_g adjacency) of the seed among the candidates that pass (i) and (ii).
///
/// With a step limit (setMaxStep > 0) a link p_k -> p_j of Eq. 18 (iii) also needs
/// |delta_j - delta_k| <= max_step: a flat top lower than r_g is otherwise joined to the
/// floor by near-vertical links from the floor at its foot to its rim. The condition is
/// symmetric, so the region is still a connected component. 0 (the default) is no limit.
///
/// Seed rules: SeedRule::kClosest is Eq. 17 (the candidate closest to the robot in the xy
/// plane of base_link). SeedRule::kBand picks, among the components, the one with most
/// candidates whose xy distance lies within seed_band of the closest candidate's; on real
/// depth data the single closest point often sits on a fragment cut off by holes.
/// Ties go to the component holding the closest candidate, then to the lowest index.
template <typename PointT>
class SeededRegionGrowing : public pcl::PCLBase<PointT> {
 public:
  using Ptr = pcl::shared_ptr<SeededRegionGrowing<PointT>>;
  using ConstPtr = pcl::shared_ptr<const SeededRegionGrowing<PointT>>;
  using NormalCloud = pcl::PointCloud<pcl::Normal>;

  /// Takes h_ground, rho_min, r_g, max_step, seed_rule and seed_band.
  void setParameters(const GreenSegParameters& parameters);
  void setGroundPlane(const GroundPlane& plane) { plane_ = plane; }
  /// One normal per input point (as the filters take them).
  void setInputNormals(const NormalCloud::ConstPtr& normals) { normals_ = normals; }
  void setMaxSurfaceHeight(float h_ground) { h_ground_ = h_ground; }
  void setRhoMin(float rho_min) { rho_min_ = rho_min; }
  void setGrowingRadius(float r_g) { r_g_ = r_g; }
  /// Largest |delta_i - delta_j| of one link; <= 0 is no limit.
  void setMaxStep(float max_step) { max_step_ = max_step; }
  void setSeedRule(SeedRule rule, float band = 0.0F) {
    seed_rule_ = rule;
    seed_band_ = band;
  }

  /// The verified ground P_ground^RG (Eq. 19), sorted by index. Empty without candidates.
  void segment(pcl::PointIndices& region);
  /// pcl::RegionGrowing-style: one cluster, the region (nothing when it is empty).
  void extract(std::vector<pcl::PointIndices>& clusters);

  /// Index of the seed p_s after segment(), -1 when there was none.
  pcl::index_t getSeedIndex() const { return seed_; }

 protected:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;

 private:
  GroundPlane plane_;
  NormalCloud::ConstPtr normals_;
  float h_ground_ = 0.12F;
  float rho_min_ = 0.9F;
  float r_g_ = 0.05F;
  float max_step_ = 0.0F;
  SeedRule seed_rule_ = SeedRule::kBand;
  float seed_band_ = 0.5F;
  PlaneComponents components_;
  pcl::index_t seed_ = -1;
};

}  // namespace pcl_greenseg
