#pragma once

#include <cstdint>
#include <vector>

#include <pcl/features/feature.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/features/centroid_grid.h"

namespace pcl_greenseg {

/// The fast path of LocalSurfaceEstimation (Eqs. 10-12, 15) for clouds without a pixel
/// grid: P_valid is binned into voxels (default 1 cm) that keep their points' count and
/// moments, and each base ground voxel's sphere of radius r is the voxels whose centroids
/// lie within r (CentroidGrid: the centroids in cubes of side r). |N_i| is the points those voxels
/// hold and the covariance their pooled moments, so a dense sphere costs its voxels, not its
/// points; every base ground point takes its voxel's answer. Like the lattice path its contract is
/// measured agreement with the kd-tree reference (docs/lattice.md), not bit-exactness.
///
/// Work buffers persist between calls.
template <typename PointT>
class VoxelLocalSurfaceEstimation : public pcl::Feature<PointT, pcl::Normal> {
 public:
  using Ptr = pcl::shared_ptr<VoxelLocalSurfaceEstimation<PointT>>;
  using ConstPtr = pcl::shared_ptr<const VoxelLocalSurfaceEstimation<PointT>>;
  using PointCloudOut = typename pcl::Feature<PointT, pcl::Normal>::PointCloudOut;

  VoxelLocalSurfaceEstimation();

  /// n_neighbors: a voxel whose sphere holds fewer points gets no normal (NaN).
  void setMinNeighbours(int min_neighbours) { n_neighbors_ = min_neighbours; }
  /// Voxel edge [m] (> 0; default 0.01).
  void setVoxelSize(float size) { voxel_size_ = size; }
  float getVoxelSize() const { return voxel_size_; }
  /// P_valid (Eq. 10's domain); without it every finite point counts.
  void setSurfaceIndices(const pcl::IndicesConstPtr& indices) { surface_indices_ = indices; }
  /// Voxels of P_valid in the last compute.
  std::size_t getVoxelCount() const { return voxel_count_; }

  /// As LocalSurfaceEstimation::computeAligned: one normal (and count) per input point.
  void computeAligned(pcl::PointCloud<pcl::Normal>& normals,
                      std::vector<std::uint32_t>* counts = nullptr);

 protected:
  bool initCompute() override;
  void computeFeature(PointCloudOut& output) override;

 private:
  static constexpr int kChannels = 10;  // n, x, y, z, xx, xy, xz, yy, yz, zz

  void buildVoxels();
  /// The voxel of point i (its position in the sorted keys), or -1 outside P_valid.
  std::int64_t voxelOf(pcl::index_t i) const { return point_voxel_[i]; }
  /// Eqs. 10-12, 15 of voxel v's sphere.
  void estimateVoxel(std::size_t v, pcl::Normal& out, std::uint32_t& count);
  template <typename Write>
  void estimateAll(Write write);

  int n_neighbors_ = 30;
  float voxel_size_ = 0.01F;
  pcl::IndicesConstPtr surface_indices_;
  std::size_t voxel_count_ = 0;

  // Per-frame state, reused across frames.
  std::vector<std::pair<std::uint64_t, pcl::index_t>> keyed_;  ///< (voxel key, point)
  std::vector<std::int64_t> point_voxel_;                      ///< per point: its voxel or -1
  std::vector<double> moments_;  ///< per voxel, about origin_: kChannels sums
  pcl::PointCloud<pcl::PointXYZ>::Ptr centroids_ =
      pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  CentroidGrid grid_;
  std::vector<pcl::Normal> voxel_normal_;
  std::vector<std::uint32_t> voxel_count_of_;
  std::vector<std::uint8_t> voxel_done_;
  std::vector<std::uint32_t> counts_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
};

}  // namespace pcl_greenseg
