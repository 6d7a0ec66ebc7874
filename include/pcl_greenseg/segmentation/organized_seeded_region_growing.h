#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <pcl/PointIndices.h>
#include <pcl/pcl_base.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/features/organized_projection.h"
#include "pcl_greenseg/segmentation/ground_plane.h"
#include "pcl_greenseg/segmentation/plane_components.h"

namespace pcl_greenseg {

/// The organized fast path of SeededRegionGrowing (Eqs. 17-19): the same region, with the
/// r_g adjacency of Eq. 18 found in the image grid.
///
/// The candidates that pass (i) and (ii) of Eq. 18 are joined with a union-find:
/// first each with its 8 grid neighbours that lie within r_g (most of the connectivity, in
/// O(1) per pixel); then every candidate on a component's border (some grid neighbour not
/// joined to it: a hole, a rejected point, a depth step) searches the conservative window
/// of OrganizedProjection::window for border candidates within r_g — the links across gaps
/// that the kd-tree's sphere sees (on a locally flat surface the far component's border
/// lies between p and any of its points within r_g). Seed rules and tie-breaking are
/// SeededRegionGrowing's, so both give the same region when they find the same components.
/// A step limit (setMaxStep) applies to both kinds of link; a grid neighbour it refuses
/// makes the pixel a border, so the window search still looks across the step.
/// The window search tests each pair once (from its first pixel in raster order: the
/// windows are conservative both ways) and skips whole runs of a row's border pixels that
/// are already in the searcher's component, so noisy ground, nearly all border and nearly
/// all one component, costs a few runs per window row rather than every pixel in it.
///
/// Work buffers persist between calls: frames of one size allocate nothing.
template <typename PointT>
class OrganizedSeededRegionGrowing : public pcl::PCLBase<PointT> {
 public:
  using Ptr = pcl::shared_ptr<OrganizedSeededRegionGrowing<PointT>>;
  using ConstPtr = pcl::shared_ptr<const OrganizedSeededRegionGrowing<PointT>>;
  using NormalCloud = pcl::PointCloud<pcl::Normal>;

  /// Takes h_ground, rho_min, r_g, max_step, seed_rule and seed_band.
  void setParameters(const GreenSegParameters& parameters);
  void setGroundPlane(const GroundPlane& plane) { plane_ = plane; }
  void setInputNormals(const NormalCloud::ConstPtr& normals) { normals_ = normals; }
  void setProjection(const OrganizedProjection& projection) { projection_ = projection; }
  void setMaxSurfaceHeight(float h_ground) { h_ground_ = h_ground; }
  void setRhoMin(float rho_min) { rho_min_ = rho_min; }
  void setGrowingRadius(float r_g) { r_g_ = r_g; }
  /// Largest |delta_i - delta_j| of one link (as SeededRegionGrowing); <= 0 is no limit.
  void setMaxStep(float max_step) { max_step_ = max_step; }
  /// The input is a lattice of every S-th pixel of `cloud` (parameter decimation; P_valid
  /// as a byte per pixel in `valid`), or nullptr: not a lattice. Two grid neighbours more
  /// than r_g apart are then still joined when the pixels between them in `cloud` chain
  /// them in steps under r_g, each in P_valid and within h_ground of the plane: the links
  /// of the full-resolution region that the lattice's spacing hides (the far floor, where
  /// two lattice rows lie 5 cm apart).
  void setFullResolution(const pcl::PointCloud<PointT>* cloud,
                         const std::vector<std::uint8_t>* valid, int decimation) {
    full_cloud_ = cloud;
    full_valid_ = valid;
    decimation_ = decimation;
  }
  void setSeedRule(SeedRule rule, float band = 0.0F) {
    seed_rule_ = rule;
    seed_band_ = band;
  }

  /// The verified ground P_ground^RG (Eq. 19), sorted by index.
  void segment(pcl::PointIndices& region);
  void extract(std::vector<pcl::PointIndices>& clusters);
  pcl::index_t getSeedIndex() const { return seed_; }
  /// Border candidates that searched a window in the last segment().
  std::size_t getBorderCount() const { return border_count_; }

 protected:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;

 private:
  pcl::index_t find(pcl::index_t i);
  void join(pcl::index_t a, pcl::index_t b);
  void linkGridNeighbours();
  void linkAcrossGaps();
  pcl::index_t chooseRoot(pcl::index_t closest, float closest_distance);
  /// gap_height > 0: true when the image line from i to j crosses a valid point more than
  /// gap_height above both (the wall of a bowl between its floor and the table outside).
  bool crossesRaisedSurface(pcl::index_t i, pcl::index_t j) const;
  /// setFullResolution: the pixels between lattice grid neighbours i and j chain them.
  bool chainedAtFullResolution(pcl::index_t i, pcl::index_t j) const;
  /// The step condition of a link i -> j (always true without a limit).
  bool stepAllowed(pcl::index_t i, pcl::index_t j) const {
    return max_step_ <= 0.0F || std::abs(delta_[i] - delta_[j]) <= max_step_;
  }

  GroundPlane plane_;
  NormalCloud::ConstPtr normals_;
  OrganizedProjection projection_;
  float h_ground_ = 0.12F;
  float rho_min_ = 0.9F;
  float r_g_ = 0.05F;
  float max_step_ = 0.0F;
  float gap_height_ = 0.0F;
  SeedRule seed_rule_ = SeedRule::kBand;
  float seed_band_ = 0.5F;
  PlaneComponents components_;
  const pcl::PointCloud<PointT>* full_cloud_ = nullptr;
  const std::vector<std::uint8_t>* full_valid_ = nullptr;
  int decimation_ = 1;
  pcl::index_t seed_ = -1;
  std::size_t border_count_ = 0;

  // Per-frame state, reused across frames.
  std::vector<std::uint8_t> eligible_;
  std::vector<std::uint8_t> border_;
  std::vector<std::uint8_t> framed_;  ///< eligible_ with a one-pixel frame (2: outside)
  std::vector<pcl::index_t> parent_;
  std::vector<float> delta_;             ///< delta_i (Eq. 5) of eligible pixels
  std::vector<pcl::index_t> members_;    ///< eligible indices, in the indices' order
  std::vector<float> member_distance_;   ///< per member: its distance to the robot (Eq. 17)
  bool members_sorted_ = true;           ///< members_ ascending (the pipeline's candidates)
  std::vector<std::uint32_t> in_band_;   ///< per root
  std::vector<int> border_columns_;      ///< border pixels' columns, row after row
  std::vector<pcl::index_t> row_start_;  ///< where each row's run starts in border_columns_
  std::vector<pcl::index_t> run_root_;   ///< per border entry: its grid component's root
  std::vector<pcl::index_t> run_end_;    ///< per border entry: end of its same-root run
  /// Per pixel (u, v): the first border entry of row v at column u or after it (the row's
  /// end when none): a window's first entry in one lookup instead of a binary search.
  std::vector<pcl::index_t> next_border_;
};

}  // namespace pcl_greenseg
