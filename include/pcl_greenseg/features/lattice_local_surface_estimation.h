#pragma once

#include <cstdint>
#include <vector>

#include <pcl/features/feature.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/features/organized_projection.h"
#include "pcl_greenseg/segmentation/ground_plane.h"

namespace pcl_greenseg {

/// The real-time path of LocalSurfaceEstimation (Eqs. 10-12, 15) for organized clouds: the
/// same outputs — normal m_i (up), kappa_i as `curvature`, |N_i| — estimated on a lattice of
/// cell x cell pixel blocks. Its contract is quality (labels measured against the exact
/// paths), not bit-exactness; OrganizedLocalSurfaceEstimation is the exact organized path.
///
/// 1. Window test per lattice cell. Summed-area tables of the cells' moments (count,
///    sum p, sum p p^T, in double) give, in O(1), the covariance of the cells covering the
///    conservative window of OrganizedProjection around the cell, which holds its whole
///    sphere. When that window is one clean plane (rho clear of rho_min, and its energy
///    off the plane, which bounds the sphere's, clear of kappa_max), so is the sphere: every base
///    ground pixel of the cell takes the window's normal and kappa, and |N_i| is the window count
///    scaled to the ellipse the sphere's disk makes on the plane.
/// 2. Sampled sphere everywhere else (near another surface, at grazing views, sparse
///    points): 9 x 9 samples of the conservative window, each standing for the step's
///    area, plus every pixel at a depth step in the window (flying pixels and rims, one or
///    two pixels wide, which the grid would step over), an exact distance test on each
///    (Eq. 10), the covariance of those inside and |N_i| as their weight; 13 x 13 when
///    that answer lies near a threshold; shared by the nearby points of a 4 x 4 pixel group.
///
/// Work buffers persist between calls: frames of one size allocate nothing.
template <typename PointT>
class LatticeLocalSurfaceEstimation : public pcl::Feature<PointT, pcl::Normal> {
 public:
  using Ptr = pcl::shared_ptr<LatticeLocalSurfaceEstimation<PointT>>;
  using ConstPtr = pcl::shared_ptr<const LatticeLocalSurfaceEstimation<PointT>>;
  using PointCloudOut = typename pcl::Feature<PointT, pcl::Normal>::PointCloudOut;

  LatticeLocalSurfaceEstimation();

  /// The thresholds the verification applies to the answers (Eqs. 14, 16, Sec. 3.2.1):
  /// a cell's window is trusted only when it is a clear candidate of them.
  struct Decisions {
    int n_neighbors = 30;
    float rho_min = 0.9F;
    float kappa_max = 0.05F;
    float kappa_noise = 0.25F;
  };
  void setDecisions(const Decisions& decisions) { decisions_ = decisions; }
  /// n_neighbors: a point with fewer (estimated) neighbours gets no normal (NaN).
  void setMinNeighbours(int min_neighbours) { decisions_.n_neighbors = min_neighbours; }
  /// Pixels per lattice cell side (>= 1; 1 is a box per pixel). Default 2.
  void setCellSize(int cell) { cell_ = cell < 1 ? 1 : cell; }
  int getCellSize() const { return cell_; }
  /// Largest pixel step between a sampled sphere's grid samples (>= 1; 1 samples every
  /// pixel of the window). Default 4.
  void setMaxSampleStep(int step) { max_step_ = step < 1 ? 1 : step; }
  /// A window is one clean plane when rho >= rho_min + rho_margin and the bound its
  /// off-plane energy puts on the sphere's kappa is <= kappa_fraction kappa_max; otherwise
  /// the cell's sphere is sampled.
  void setClearMargins(float rho_margin, float kappa_fraction) {
    clear_rho_ = rho_margin;
    clear_kappa_ = kappa_fraction;
  }
  /// P_valid (Eq. 10's domain); without it every finite point counts.
  void setSurfaceIndices(const pcl::IndicesConstPtr& indices) { surface_indices_ = indices; }
  void setProjection(const OrganizedProjection& projection) { projection_ = projection; }
  /// The global ground plane: the surface orientation that shapes the box.
  void setGroundPlane(const GroundPlane& plane) { plane_ = plane; }
  /// Base ground pixels the last compute took from a sampled sphere.
  std::size_t getSampledCount() const { return sampled_count_; }

  /// As LocalSurfaceEstimation::computeAligned: one normal (and count) per input point.
  void computeAligned(pcl::PointCloud<pcl::Normal>& normals,
                      std::vector<std::uint32_t>* counts = nullptr);

 protected:
  bool initCompute() override;
  void computeFeature(PointCloudOut& output) override;

 private:
  static constexpr int kChannels = 10;       // n, x, y, z, xx, xy, xz, yy, yz, zz
  static constexpr int kBlockCells = 4;      ///< cells per block side: blocks are tested first
  static constexpr double kDepthStep = 0.3;  ///< a step: 4-neighbours over 0.3 r apart
  static constexpr int kReuseCells = 2;      ///< cells per side sharing a sampled sphere
  static constexpr int kCoarseReach = 4;     ///< samples each side of a sampled sphere: 9 x 9
  static constexpr int kFineReach = 6;       ///< near a threshold: 13 x 13

  /// What one cell's box says, shared by the cell's pixels.
  struct CellAnswer {
    pcl::Normal normal;
    std::uint32_t count = 0;
    bool sample = false;  ///< the box is not the sphere here: sample each pixel
  };

  void buildCellTables();
  /// Marks the pixels at depth steps and lists them per image row.
  void markDepthSteps();
  /// Channel sums over the cells [cu0, cu1] x [cv0, cv1] (inclusive).
  void boxSums(int cu0, int cv0, int cu1, int cv1, double* sums) const;
  /// The window test of the span x span cells from (cu, cv).
  void estimateRegion(int cu, int cv, int span, CellAnswer& answer) const;
  /// Eqs. 10-12, 15 on 9 x 9 samples of p's window.
  void sampleSphere(pcl::index_t i, int reach, pcl::Normal& out, std::uint32_t& count) const;
  /// Every index's answer: write(slot, point index, normal, |N_i|).
  template <typename Write>
  void estimateAll(Write write);
  /// A sampled answer whose label a denser sampling could change.
  bool nearThreshold(const pcl::Normal& surface, std::uint32_t count) const;

  Decisions decisions_;
  int cell_ = 2;
  int max_step_ = 4;  ///< largest pixel step of a sampled sphere's grid
  float clear_rho_ = 0.02F;
  float clear_kappa_ = 0.6F;
  pcl::IndicesConstPtr surface_indices_;
  OrganizedProjection projection_;
  GroundPlane plane_;
  std::size_t sampled_count_ = 0;

  // Per-frame state, reused across frames.
  std::vector<std::uint8_t> valid_;   ///< P_valid mask per pixel: 1, or 2 at a depth step
  std::vector<int> step_columns_;     ///< the step pixels' columns, row after row
  std::vector<int> step_row_start_;   ///< where each row's run starts in step_columns_
  std::vector<std::uint8_t> wanted_;  ///< one byte per group: its sampled sphere is reset
  std::vector<double> table_;         ///< (cells_u + 1) x (cells_v + 1) x kChannels
  std::vector<double> row_;           ///< one row of cells' sums while building
  /// A cell's first sampled sphere, for the cell's other points.
  struct SampledSphere {
    pcl::Normal normal;
    std::uint32_t count = 0;
    pcl::index_t around = -1;  ///< the point it was drawn around; -1: none yet
    bool clear = false;        ///< clear of every threshold: others may take it
  };
  std::vector<SampledSphere> sampled_;  ///< per group of kReuseCells x kReuseCells cells
  int groups_u_ = 0;
  std::vector<CellAnswer> block_answers_;
  std::vector<std::uint8_t> block_wanted_;
  int blocks_u_ = 0;
  std::vector<std::uint32_t> counts_;
  int cells_u_ = 0, cells_v_ = 0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3f camera_normal_ = Eigen::Vector3f::UnitZ();  ///< plane normal, camera frame
};

}  // namespace pcl_greenseg
