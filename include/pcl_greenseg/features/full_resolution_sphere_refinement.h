#pragma once

#include <cstdint>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/types.h>

#include "pcl_greenseg/features/organized_projection.h"
#include "pcl_greenseg/features/sphere_row_moments.h"

namespace pcl_greenseg {

/// Eq. 10's sphere of a lattice sample taken on the full-resolution cloud, for the samples
/// whose sphere the lattice holds too thinly (parameter `decimation`, docs/decimation.md).
///
/// The lattice keeps every S-th row. Far down a floor seen at a grazing angle, Eq. 10's
/// sphere spans a few image rows; on the lattice it holds one or two, its normal's tilt
/// across the rows is barely constrained and Eq. 14 rejects the floor there (11 % of the
/// floor beyond 2 m on the greenhouse trials, against under 1 % at full resolution). Those
/// spheres are the small ones, so taking them exactly on every pixel costs little: each
/// sample where the disk in which the sphere cuts a plane parallel to the ground plane
/// spans fewer than setMaxLatticeRows lattice rows in the image gets the exact sphere of the
/// full-resolution P_valid — m_i, kappa_i (Eqs. 11-12, 15), |N_i| — every pixel of its
/// conservative window (OrganizedProjection::window) tested against r. The window's rows are
/// summed eight pixels at a time (SphereRowMoments) from structure-of-arrays copies of the
/// cloud, made once a frame when a sample needs them.
///
/// Work buffers persist between calls: frames of one size allocate nothing.
template <typename PointT>
class FullResolutionSphereRefinement {
 public:
  using PointCloud = pcl::PointCloud<PointT>;

  /// The full-resolution cloud (in the lattice's frame), its P_valid as a byte per pixel
  /// and S. The cloud and mask must outlive the calls to refine; set them again when
  /// either changes (the copies are made from them once).
  void setFullResolution(const PointCloud& cloud, const std::vector<std::uint8_t>& valid,
                         int decimation) {
    cloud_ = &cloud;
    valid_ = &valid;
    decimation_ = decimation;
    sized_ = false;
    row_copied_.assign(cloud.height, 0);
  }
  void setRadius(float radius) { radius_ = radius; }
  /// n_neighbors at full resolution: fewer in the sphere, no normal (NaN).
  void setMinNeighbours(int min_neighbours) { min_neighbours_ = min_neighbours; }
  /// A sample is refined when its disk spans fewer lattice rows than this (0 = never).
  void setMaxLatticeRows(int rows) { max_lattice_rows_ = rows; }
  int getMaxLatticeRows() const { return max_lattice_rows_; }
  /// What setFullResolution set (nullptr before).
  const PointCloud* getFullCloud() const { return cloud_; }
  const std::vector<std::uint8_t>* getFullValid() const { return valid_; }
  int getDecimation() const { return decimation_; }
  bool enabled() const { return cloud_ != nullptr && max_lattice_rows_ > 0 && decimation_ > 1; }

  /// For each of `points` (lattice indices) whose disk, on `projection` (the lattice's)
  /// and about the plane normal `up` (in the cloud's frame), is thin: its exact
  /// full-resolution sphere, written into the lattice's aligned outputs (|N_i| as the
  /// lattice counts it: the full count over S^2, rounded up) and appended to `refined`.
  void refine(const OrganizedProjection& projection, const Eigen::Vector3f& up,
              const PointCloud& lattice, const pcl::Indices& points,
              pcl::PointCloud<pcl::Normal>& normals, std::vector<std::uint32_t>& counts,
              pcl::Indices& refined);

  /// Eq. 10's sphere of full-resolution pixel (u, v) over the window of half widths
  /// (half_u, half_v), eight pixels at a time in float: the normal (NaN when |N_i| <
  /// n_neighbors or no unique normal) and |N_i|. row_step > 1 sums every row_step-th row
  /// (the centre's among them) and counts each row_step times: a sampled sphere, for windows
  /// many rows tall. column_step 2 sums the columns of the centre's parity alone and counts
  /// each twice (the copies hold each row's even columns, then its odd ones, so that either
  /// parity is contiguous).
  std::uint32_t sphereAt(int u, int v, int half_u, int half_v, pcl::Normal& normal,
                         int row_step = 1, int column_step = 1);

  /// The image rows [pixels of `projection`] spanned by the disk of radius r about p on the
  /// plane of normal `up` (first order: r times the v gradient's part in the plane).
  static float diskRows(const OrganizedProjection& projection, const Eigen::Vector3f& p,
                        const Eigen::Vector3f& up, float radius);

 private:
  /// Row y of soa_x_, soa_y_, soa_z_ (copyRowByParity), made the first time a sphere reads
  /// it: a frame's boundary tests read some of its rows (every k-th of a window), and copying
  /// every row cost learn0's -realtime upsampling 0.3 ms more (driver).
  void ensureRow(int y);

  const PointCloud* cloud_ = nullptr;
  const std::vector<std::uint8_t>* valid_ = nullptr;
  int decimation_ = 1;
  float radius_ = 0.05F;
  int min_neighbours_ = 30;
  int max_lattice_rows_ = 0;
  std::vector<float> soa_x_, soa_y_, soa_z_;
  bool sized_ = false;                    ///< the copies have the cloud's size
  std::vector<std::uint8_t> row_copied_;  ///< per image row: the copies hold it
  std::vector<SphereRowMoments::Run> runs_;
};

}  // namespace pcl_greenseg
