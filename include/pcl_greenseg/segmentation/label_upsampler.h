#pragma once

#include <cstdint>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/types.h>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/features/full_resolution_sphere_refinement.h"
#include "pcl_greenseg/features/organized_projection.h"
#include "pcl_greenseg/filters/raised_rule.h"
#include "pcl_greenseg/segmentation/greenseg_result.h"
#include "pcl_greenseg/segmentation/ground_plane.h"

namespace pcl_greenseg {

/// Carries the verification stage (Eqs. 10-21) of a lattice — every S-th pixel of an
/// organized cloud in both directions, pixel (i, j) of the lattice being pixel (S i, S j) of
/// the cloud — back to every pixel of the cloud (parameter `decimation`), in one pass that
/// also gives every pixel its Eq. 6 label.
///
/// A base ground pixel takes the final label, m_i, kappa_i, rho_i and |N_i| (scaled by S^2,
/// the share of the pixels a lattice sphere holds) of the base ground sample nearest to it
/// in 3D among the lattice pixels around it: the up to 2 x 2 whose cell it lies in, else
/// the 4 x 4 around those (ties: the first in row-major order). Taking the nearest sample,
/// not a vote, keeps a pixel on its own side of a depth step: an object's foot takes the
/// object's samples, the floor beside it the floor's. A pixel with no base ground sample
/// around it is rejected ground (Eq. 21) and becomes an obstacle: its neighbourhood is all
/// obstacle, no data or off the plane.
///
/// At a label change the nearest sample is not always enough: a stem or a leaf's edge one
/// or two pixels wide has no sample of its own, and its pixels lie nearest to the floor's
/// samples. With setBoundaryTest, a pixel (u, v), not a sample, that would take a ground
/// sample's label while one of the 2 x 2 samples from lattice pixel (u / S, v / S) is
/// neither ground nor missing decides on its own Eq. 10 sphere on every pixel instead:
/// ground when it passes Eqs. 14 and 16, noise without a surface (too few neighbours), else
/// rejected ground, obstacle or noise as Eq. 20 makes it. (The cell alone is not enough: a
/// pixel on a sample row has two samples in its cell, both on the floor, and the stem in
/// the next sample row.) With BoundaryTest::reach > 0 only such a sample within `reach` of
/// the pixel in 3D puts it to the test: a sample farther away is a leaf above the floor or
/// a plant behind it, which the pixel's sphere does not hold. With BoundaryTest::ring the
/// test then takes one ring at full resolution: every ground pixel, not a sample and not
/// tested yet, beside (8-neighbourhood) a base ground pixel that the transfer rejected decides
/// on its own sphere — the foot of a stem or a leaf's edge whose lattice samples all lie on
/// the floor. The ring's own rejections make no further ring.
template <typename PointT>
class LabelUpsampler {
 public:
  using PointCloud = pcl::PointCloud<PointT>;

  /// Eq. 6 as the base stage applies it.
  struct BaseTest {
    const GroundPlane* plane = nullptr;  ///< nullptr: no plane found
    float h_ground = 0.12F;
    float robot_height = 0.5F;
    HeightReference reference = HeightReference::kPlane;
  };

  /// The pixels at a label change decide on their own spheres (sphere nullptr: off).
  struct BoundaryTest {
    FullResolutionSphereRefinement<PointT>* sphere = nullptr;  ///< on the cloud
    OrganizedProjection projection;  ///< the cloud's, for the spheres' windows
    float radius = 0.05F;            ///< r
    float rho_min = 0.9F;
    float kappa_max = 0.05F;
    float kappa_noise = 0.25F;
    RaisedRule raised;
    /// A sphere sums at most about this many rows from its centre to its window's edge
    /// (every k-th row, the count times k; 0 = every row).
    int rows_per_half = 0;
    /// 2: every second column of a row, the centre's parity, the count times 2 (1 = every).
    int column_step = 1;
    /// [m] > 0: a sample that is neither ground nor missing tests the pixel only when it
    /// lies within this distance of it (0: whatever its distance).
    float reach = 0.0F;
    /// Then also the untested ground pixels beside rejected base ground (one ring).
    bool ring = false;
  };

  /// What one transfer found.
  struct Counts {
    std::size_t base_ground = 0;        ///< |P_ground^(0)|
    std::size_t verified = 0;           ///< base ground that stays ground (Eq. 20)
    std::size_t orphans = 0;            ///< base ground with no base ground sample around it
    std::size_t boundary_tested = 0;    ///< pixels that took their own sphere
    std::size_t boundary_rejected = 0;  ///< of those, rejected ground
  };

  void setBoundaryTest(const BoundaryTest& test) { boundary_ = test; }
  const BoundaryTest& getBoundaryTest() const { return boundary_; }

  /// S >= 2.
  void setDecimation(int decimation) { decimation_ = decimation; }
  int getDecimation() const { return decimation_; }

  /// The lattice of a width x height cloud: ceil(width / S) x ceil(height / S).
  static std::uint32_t latticeSize(std::uint32_t size, int decimation) {
    const auto s = static_cast<std::uint32_t>(decimation);
    return (size + s - 1) / s;
  }

  /// Labels every pixel of `cloud` (in base_link) whose `valid` entry is non-zero (P_valid,
  /// Eq. 2): Eq. 6 by `base`, then its base ground from `lattice`. Writes every pixel's
  /// normal, rho and |N_i| (NaN / 0 off the base ground) and `obstacles`, Eq. 21's
  /// P_obs^RG in index order (base obstacles and all rejected ground). Other pixels keep
  /// their labels. Throws std::invalid_argument when the lattice is not the cloud's.
  Counts transfer(PointCloud& cloud, const std::vector<std::uint8_t>& valid, const BaseTest& base,
                  const GreenSegResult& lattice, pcl::PointCloud<pcl::Normal>& normals,
                  std::vector<float>& rho, std::vector<std::uint32_t>& neighbours,
                  pcl::Indices& obstacles);

 private:
  /// Lattice row j's flags: which samples are valid base ground.
  void readSampleRow(const PointCloud& cloud, const std::vector<std::uint8_t>& valid,
                     const BaseTest& base, int j);
  /// The lattice pixel of i0..i1 x j0..j1 (inclusive, clamped to the lattice) whose sample
  /// is base ground and nearest to `point`, or -1.
  std::int64_t nearestSample(const PointCloud& cloud, const Eigen::Vector3f& point, int i0, int i1,
                             int j0, int j1) const;

  /// nearestSample over a cell, i1 <= i0 + 1 and j1 <= j0 + 1 inside the lattice, unrolled.
  std::int64_t nearestInCell(const PointT* points, std::size_t width, const Eigen::Vector3f& point,
                             int i0, int i1, int j0, int j1) const;
  /// A sample labelled neither ground nor unknown: a label change for its neighbours.
  static bool isChange(std::uint32_t label) {
    return label != toValue(Label::kGround) && label != toValue(Label::kUnknown);
  }
  /// cell_changes_ for the cells of lattice row j: whether any sample of lattice pixels
  /// i..i+1 x j..j+1 (clamped) is labelled neither ground nor unknown.
  void readCellChanges(const pcl::PointCloud<pcl::PointXYZL>& samples, int j);
  /// Whether a sample of lattice pixels i0..i1 x j0..j1 (inside the lattice) labelled
  /// neither ground nor unknown lies within sqrt(reach2) of `point`.
  bool changeWithin(const PointT* points, std::size_t width,
                    const pcl::PointCloud<pcl::PointXYZL>& samples, const Eigen::Vector3f& point,
                    int i0, int i1, int j0, int j1, float reach2) const;
  /// BoundaryTest::ring after the transfer: the untested ground pixels beside base ground
  /// that the transfer rejected take their own spheres; the rejected join `obstacles`.
  void testRing(PointCloud& cloud, const GroundPlane& plane, pcl::PointCloud<pcl::Normal>& normals,
                std::vector<float>& rho, std::vector<std::uint32_t>& neighbours,
                pcl::Indices& obstacles, Counts& counts);
  /// The label pixel (u, v) at p takes on its own sphere; writes its surface.
  Label boundaryVerdict(int u, int v, const Eigen::Vector3f& p, const GroundPlane& plane,
                        pcl::Normal& normal, float& rho, std::uint32_t& count) const;

  int decimation_ = 2;
  BoundaryTest boundary_;
  std::uint32_t lattice_width_ = 0, lattice_height_ = 0;
  std::vector<std::uint8_t> sample_is_ground_;  ///< per lattice pixel
  std::vector<std::uint8_t> cell_changes_;      ///< per cell of the current lattice row
  /// BoundaryTest::ring: per pixel what the transfer made of it; per column of the row
  /// being scanned, rejected ground in it or the rows beside it, and the pixels to test;
  /// the ring's rejections and their merge into the obstacles.
  enum PixelState : std::uint8_t { kOther = 0, kGroundUntested, kGroundTested, kRejected };
  std::vector<std::uint8_t> state_, near_, ring_candidates_;
  pcl::Indices ring_rejected_, merged_;
};

}  // namespace pcl_greenseg
