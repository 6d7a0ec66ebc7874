#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <pcl/features/feature.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/common/thread_team.h"
#include "pcl_greenseg/features/neighbourhood_bracket.h"
#include "pcl_greenseg/features/organized_projection.h"
#include "pcl_greenseg/features/sphere_tile_grid.h"
#include "pcl_greenseg/filters/raised_rule.h"
#include "pcl_greenseg/segmentation/ground_plane.h"

namespace pcl_greenseg {

/// The organized fast path of LocalSurfaceEstimation (Eqs. 10-12, 15): the same outputs —
/// normal m_i (up), kappa_i as `curvature`, |N_i| — found in the image grid instead of a
/// kd-tree.
///
/// How, and why it stays exact where it matters:
/// 1. Box estimate, O(1) per point. Summed-area tables of the moments (count, sum p,
///    sum p p^T) over P_valid, in 64-bit fixed point (a box's sums are exact integers; its
///    covariance is formed from them in double, 1e-8 relative at worst). The sphere of Eq. 10 meets
///    a locally planar surface in a disk of radius r; its image is an ellipse whose shape follows
///    from the depth and the viewing angle (the surface taken parallel to the ground plane). The
///    box has the ellipse's second moments (a uniform box of half width A has variance A(A+1)/3),
///    so on a plane the box covariance is the disk's: same normal, same kappa. |N_i| is the box
///    count scaled by ellipse area / box area.
/// 2. Certification. The box answer is kept only when it cannot change a label: the box
///    holds no points far outside the sphere (its in-plane spread about p is the disk's,
///    which catches depth discontinuities: a table edge over the floor), the view is not
///    grazing, and |N_i|, rho_i and kappa_i are clear of n_neighbors, rho_min, kappa_max
///    and kappa_noise by the margins. A candidate must also pass a bound: the sphere lies
///    in the conservative window of OrganizedProjection::window, so its energy off the box
///    plane is at most the window's, which bounds kappa_i (another surface anywhere within
///    r shows).
/// 3. Bracket, for what the box leaves open (mostly points within r of another surface),
///    grouped by 4 x 4 image tile: SphereTileGrid classifies the window's tiles and quads
///    against the group, then (when the group's own bracket proves nothing) against each
///    2 x 2 quarter of it, then each point's open quads; the quads wholly inside its sphere
///    and those not wholly outside bracket it, and NeighbourhoodBracket proves the label
///    from the two (rigorous bounds, no margins to tune) without testing a point.
/// 4. Exact pass for the rest: the straddling quads' pixels tested one by one with FLANN's
///    arithmetic; with the inside quads' moments that is the kd-tree's sphere exactly.
///
/// Work buffers and worker threads persist between calls: processing frames of one size
/// allocates nothing and starts no thread.
template <typename PointT>
class OrganizedLocalSurfaceEstimation : public pcl::Feature<PointT, pcl::Normal> {
 public:
  using Ptr = pcl::shared_ptr<OrganizedLocalSurfaceEstimation<PointT>>;
  using ConstPtr = pcl::shared_ptr<const OrganizedLocalSurfaceEstimation<PointT>>;
  using PointCloudOut = typename pcl::Feature<PointT, pcl::Normal>::PointCloudOut;

  /// The thresholds whose decisions the box estimate must not change.
  struct Decisions {
    int n_neighbors = 30;
    float rho_min = 0.9F;
    float kappa_max = 0.05F;
    float kappa_noise = 0.25F;
    /// GreenSegParameters::density_fill: n_neighbors follows the sample density (0 = off).
    float density_fill = 0.0F;
    /// Eq. 14's addition for what lies on the floor: its thresholds are decisions too.
    RaisedRule raised;
  };

  /// Margins around the thresholds inside which the exact pass decides.
  struct Margins {
    float rho = 0.03F;               ///< absolute, on rho, for a box candidate
    float rho_reject = 0.2F;         ///< a box rejection needs rho <= rho_min - this
    float kappa = 0.35F;             ///< relative, on kappa_max and kappa_noise
    float kappa_bound = 0.8F;        ///< the window's kappa bound below kappa_max times this
    float neighbours = 1.5F;         ///< box |N_i| below n_neighbors times this -> exact
    float spread = 1.25F;            ///< box in-plane spread above the disk's times this
    float reject_spread = 1.05F;     ///< the same, for a box rejection
    float min_cos_incidence = 0.2F;  ///< |cos| of the view ray to the surface below this
  };

  OrganizedLocalSurfaceEstimation();

  void setMinNeighbours(int min_neighbours) { decisions_.n_neighbors = min_neighbours; }
  int getMinNeighbours() const { return decisions_.n_neighbors; }
  void setDecisions(const Decisions& decisions) { decisions_ = decisions; }
  void setMargins(const Margins& margins) { margins_ = margins; }
  const Margins& getMargins() const { return margins_; }
  /// Every point through the exact pass (the box estimate off): slow, for checking.
  void setExactOnly(bool exact_only) { exact_only_ = exact_only; }
  /// Threads for one frame (as PCL's *OMP estimators: 0 = one per hardware thread): the
  /// tables, the box estimate and the tile groups. Every point's answer is computed alone
  /// and the tables' sums are exact, so the output is the same bit for bit whatever the
  /// number. Default 1.
  void setNumberOfThreads(unsigned int threads) { threads_ = threads; }
  unsigned int getNumberOfThreads() const { return threads_; }

  /// P_valid (Eq. 10's domain); without it every finite point counts.
  void setSurfaceIndices(const pcl::IndicesConstPtr& indices) { surface_indices_ = indices; }
  /// The image model of the input cloud (fitted or set from intrinsics).
  void setProjection(const OrganizedProjection& projection) { projection_ = projection; }
  /// The global ground plane: it shapes the box, and rho_i = |m_i^T n| is certified on it.
  void setGroundPlane(const GroundPlane& plane) { plane_ = plane; }

  const std::vector<int>& getNeighbourCounts() const { return neighbour_counts_; }
  /// Points the last compute decided in the exact pass.
  std::size_t getExactCount() const { return exact_count_; }

  /// As LocalSurfaceEstimation::computeAligned: one normal (and count) per input point.
  void computeAligned(pcl::PointCloud<pcl::Normal>& normals,
                      std::vector<std::uint32_t>* counts = nullptr);

 protected:
  bool initCompute() override;
  void computeFeature(PointCloudOut& output) override;

 private:
  static constexpr int kChannels = 10;                // n, x, y, z, xx, xy, xz, yy, yz, zz
  static constexpr std::size_t kPointsPerRun = 4096;  ///< a thread's unit of the box pass

  /// Threads for this input: setNumberOfThreads, at most one per run of points.
  std::size_t threadCount() const;

  void buildMomentTables();
  /// Channel sums over the pixel box [u0, u1] x [v0, v1] (inclusive).
  void boxSums(int u0, int v0, int u1, int v1, std::int64_t* sums) const;
  /// n^2 times the covariance of the points behind `sums`, in fixed-point units squared.
  static Eigen::Matrix3d scaledCovariance(const std::int64_t* sums);
  /// Normal (z up) and kappa of a unit-trace covariance without an eigen solver, when they
  /// make a clear candidate of rho_min and kappa_max; false otherwise.
  bool floorSurface(const Eigen::Matrix3d& unit_trace, pcl::Normal& out) const;
  /// Box estimate of point i; false when it is not certified.
  bool estimateBox(pcl::index_t i, pcl::Normal& out, int& count) const;
  /// Normal, kappa and |N_i| from the sphere's exact moments (Eqs. 11-12, 15).
  void exactSurface(const double* sums, pcl::Normal& out, int& count, int needed) const;
  /// |N_i| the point p needs (neededNeighbours of its sample density).
  int neededAt(const Eigen::Vector3f& p) const {
    if (!(decisions_.density_fill > 0.0F)) return decisions_.n_neighbors;
    return neededNeighbours(
        decisions_.n_neighbors, decisions_.density_fill,
        projection_.expectedNeighbours(p, plane_.normal, static_cast<float>(this->search_radius_)));
  }
  /// Whether the raised rule's thresholds decide point p too.
  bool raisedAt(const Eigen::Vector3f& p) const {
    return decisions_.raised.raised(plane_.signedDistance(p));
  }
  /// Every index: the box estimate, else its sphere in its image tile's group — settled by
  /// the group's, its quarter's or the point's tile bracket when that proves the label,
  /// else exactly.
  /// write(slot, point index, normal, |N_i|).
  template <typename Write>
  void estimateAll(Write write);
  /// The box estimate of indices [begin, end); what it leaves open to `pending`.
  template <typename Write>
  void estimateBoxes(std::size_t begin, std::size_t end,
                     std::vector<std::pair<pcl::index_t, std::size_t>>& pending,
                     Write& write) const;
  /// The open points of image tile t (grouped_[tile_starts_[t], tile_starts_[t + 1])), on
  /// one thread's scratch; `exact` counts those decided in the exact pass.
  template <typename Write>
  void settleTile(std::size_t t, SphereTileGrid::Scratch& scratch, std::size_t& exact,
                  Write& write);
  /// Writes the label the bracket proves for every point of grouped_[begin, end); false
  /// when it proves none.
  template <typename Write>
  bool settleFromBracket(const NeighbourhoodBracket::Moments& inner,
                         const NeighbourhoodBracket::Moments& outer, std::size_t begin,
                         std::size_t end, Write& write) const;
  /// One pending point (index, slot): its own bracket, else its sphere exactly.
  template <typename Write>
  void estimatePoint(const std::pair<pcl::index_t, std::size_t>& entry,
                     SphereTileGrid::Scratch& scratch, std::size_t& exact, Write& write) const;

  Decisions decisions_;
  Margins margins_;
  bool exact_only_ = false;
  unsigned int threads_ = 1;
  pcl::IndicesConstPtr surface_indices_;
  OrganizedProjection projection_;
  GroundPlane plane_;

  // Per-frame state, reused across frames.
  std::vector<std::uint8_t> valid_;         ///< P_valid mask, one byte per pixel
  std::vector<std::int64_t> moments_;       ///< (W+1) x (H+1) x kChannels summed-area table
  std::vector<std::int64_t> band_offsets_;  ///< threads: the table rows above each band
  std::vector<float> band_extent_;
  std::vector<std::size_t> band_count_;
  SphereTileGrid grid_;
  std::vector<std::pair<pcl::index_t, std::size_t>> pending_, grouped_;         ///< (point, slot)
  std::vector<std::vector<std::pair<pcl::index_t, std::size_t>>> run_pending_;  ///< per run
  std::vector<SphereTileGrid::Scratch> scratches_;                              ///< one per thread
  std::vector<std::size_t> thread_exact_;  ///< exact-pass points per thread
  ThreadTeam team_;                        ///< the frame's worker threads, kept for the next frame
  std::vector<std::size_t> tile_starts_, tile_fill_;
  NeighbourhoodBracket bracket_{NeighbourhoodBracket::Thresholds()};
  Eigen::Vector3f origin_ = Eigen::Vector3f::Zero();
  Eigen::Vector3f camera_normal_ = Eigen::Vector3f::UnitZ();  ///< the plane normal, camera frame
  Eigen::Vector3f half_pixel_u_ = Eigen::Vector3f::Zero();    ///< half a pixel along u, on z = 1
  Eigen::Vector3f half_pixel_v_ = Eigen::Vector3f::Zero();
  float n_dot_half_pixel_u_ = 0.0F, n_dot_half_pixel_v_ = 0.0F;
  double scale_ = 1e4;        ///< fixed-point units per metre
  double inv_scale2_ = 1e-8;  ///< 1 / scale_^2
  std::vector<int> neighbour_counts_;
  std::size_t exact_count_ = 0;
};

}  // namespace pcl_greenseg
