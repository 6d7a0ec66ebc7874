#pragma once

#include <cstdint>
#include <vector>

#include <pcl/features/feature.h>
#include <pcl/point_types.h>

namespace pcl_greenseg {

/// Local surface of Eqs. 10-12 and 15 for every indexed point (the base ground
/// P_ground^(0)): the covariance C_i of its radius-r neighbourhood N_i over the search
/// surface (P_valid), the unit eigenvector m_i of the smallest eigenvalue (oriented up,
/// m_z >= 0) as normal_x/y/z, and kappa_i = lambda_min / (lambda_1 + lambda_2 + lambda_3)
/// as `curvature` (PCL's own definition). |N_i| counts p_i itself.
///
/// A point with |N_i| < min_neighbours (n_neighbors, Sec. 3.2.1), or whose neighbourhood
/// has no unique normal (all neighbours identical or collinear), gets NaN normal and
/// curvature: it has no local surface and becomes noise in the fusion.
///
/// This is the reference path: neighbourhoods come from a kd-tree radius search, exactly
/// the sphere of Eq. 10.
template <typename PointT>
class LocalSurfaceEstimation : public pcl::Feature<PointT, pcl::Normal> {
 public:
  using Ptr = pcl::shared_ptr<LocalSurfaceEstimation<PointT>>;
  using ConstPtr = pcl::shared_ptr<const LocalSurfaceEstimation<PointT>>;
  using PointCloudOut = typename pcl::Feature<PointT, pcl::Normal>::PointCloudOut;

  LocalSurfaceEstimation();

  /// n_neighbors of Table 2.
  void setMinNeighbours(int min_neighbours) { min_neighbours_ = min_neighbours; }
  int getMinNeighbours() const { return min_neighbours_; }

  /// The points of the search surface that form P_valid (Eq. 10's domain). Without it every
  /// finite surface point counts.
  void setSurfaceIndices(const pcl::IndicesConstPtr& indices) { surface_indices_ = indices; }

  /// |N_i| of every output point, in output order, after compute().
  const std::vector<int>& getNeighbourCounts() const { return neighbour_counts_; }

  /// compute(), laid out the way the verification filters take normals: one normal per
  /// *input* point (same width and height), NaN where no index asked for one; `counts` (if
  /// given) likewise holds |N_i| per input point, 0 elsewhere.
  void computeAligned(pcl::PointCloud<pcl::Normal>& normals,
                      std::vector<std::uint32_t>* counts = nullptr);

 protected:
  bool initCompute() override;
  void computeFeature(PointCloudOut& output) override;

 private:
  int min_neighbours_ = 30;
  pcl::IndicesConstPtr surface_indices_;
  std::vector<int> neighbour_counts_;
};

}  // namespace pcl_greenseg
