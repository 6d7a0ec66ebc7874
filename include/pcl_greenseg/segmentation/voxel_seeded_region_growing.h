#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <pcl/PointIndices.h>
#include <pcl/pcl_base.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/features/centroid_grid.h"
#include "pcl_greenseg/segmentation/ground_plane.h"
#include "pcl_greenseg/segmentation/plane_components.h"

namespace pcl_greenseg {

/// The fast path of SeededRegionGrowing (Eqs. 17-19) for clouds without a pixel grid: the
/// candidates that pass (i) and (ii) of Eq. 18 are binned into voxels (default 1 cm), and
/// voxels whose centroids lie within r_g are joined (a union-find over the centroids'
/// CentroidGrid; the step limit on the voxels' mean delta). The seed rules are
/// SeededRegionGrowing's, on points: the candidate closest to the robot (Eq. 17), or the
/// component with most candidates within seed_band of it. The region is every candidate
/// of the seed's component. Its contract is measured agreement with the reference.
template <typename PointT>
class VoxelSeededRegionGrowing : public pcl::PCLBase<PointT> {
 public:
  using NormalCloud = pcl::PointCloud<pcl::Normal>;

  /// Takes h_ground, rho_min, r_g, max_step, seed_rule and seed_band.
  void setParameters(const GreenSegParameters& parameters);
  void setGroundPlane(const GroundPlane& plane) { plane_ = plane; }
  void setInputNormals(const NormalCloud::ConstPtr& normals) { normals_ = normals; }
  /// Voxel edge [m] (> 0; default 0.01).
  void setVoxelSize(float size) { voxel_size_ = size; }

  /// The verified ground P_ground^RG (Eq. 19), sorted by index.
  void segment(pcl::PointIndices& region);
  pcl::index_t getSeedIndex() const { return seed_; }

 protected:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;

 private:
  int find(int v);
  int chooseRoot(pcl::index_t closest, float closest_distance);

  GroundPlane plane_;
  NormalCloud::ConstPtr normals_;
  float h_ground_ = 0.12F, rho_min_ = 0.9F, r_g_ = 0.05F, max_step_ = 0.0F;
  SeedRule seed_rule_ = SeedRule::kBand;
  float seed_band_ = 0.5F;
  PlaneComponents components_;
  float voxel_size_ = 0.01F;
  pcl::index_t seed_ = -1;

  // Per-frame state, reused across frames.
  std::vector<std::pair<std::uint64_t, pcl::index_t>> keyed_;  ///< (voxel key, candidate)
  std::vector<int> voxel_of_;                                  ///< per keyed_ entry
  std::vector<int> parent_;                                    ///< per voxel
  std::vector<float> mean_delta_;                              ///< per voxel
  std::vector<std::uint32_t> in_band_;                         ///< per voxel root
  pcl::PointCloud<pcl::PointXYZ>::Ptr centroids_ =
      pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  CentroidGrid grid_;
  pcl::Indices members_;  ///< the candidates, for the seed (Eq. 17)
};

}  // namespace pcl_greenseg
