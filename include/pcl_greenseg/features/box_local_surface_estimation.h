#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <pcl/features/feature.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/common/thread_team.h"
#include "pcl_greenseg/features/organized_projection.h"
#include "pcl_greenseg/features/sphere_row_moments.h"
#include "pcl_greenseg/segmentation/ground_plane.h"

namespace pcl_greenseg {

/// The real-time path of LocalSurfaceEstimation (Eqs. 10-12, 15) for organized clouds: the
/// same outputs — normal m_i (up), kappa_i as `curvature`, |N_i| — from box sums wherever a
/// box can stand for Eq. 10's sphere, and from the sphere, sampled, where none can. Its
/// contract is quality (labels measured against the exact organized path), not
/// bit-exactness.
///
/// - **The box stands for the disk.** Around a point, the sphere of Eq. 10 cuts the ground
///   in a disk of radius r. The box is the image rectangle whose half widths are setBoxSide
///   (0.75) times those of that disk's image, quantized to 2 x 2 pixel cells. Its count and
///   its in-plane spread are rescaled to the disk's (pi r^2 and r^2 / 2) through the
///   projection's Jacobian on the plane, so that |N_i| and kappa of a plane are the
///   sphere's whatever the box's shape (Eq. 15 as lambda_0 / (lambda_0 + s (lambda_1 +
///   lambda_2)), s the disk's spread over the box's).
/// - **A depth gate instead of a sphere proof.** Eq. 10 keeps only points within r of p_i.
///   Inside a box, a point of another surface is farther from p_i than r mostly along the
///   ray: an object's face seen next to the table lies, along its ray, more than r in front
///   of the table behind it. So the box sums only the points within a distance of the plane
///   along their own ray (|delta| / |n . ray|, setDepthGate, default r): one summed-area
///   table over the cells gives each box in O(1).
/// - **The sphere where no box stands for it.** A point beyond the gate (the lower part of
///   an object, which the base band takes in), or off the surface its box found (the foot
///   of a wall, a rail a few centimetres high), takes Eq. 10's sphere itself, sampled: the
///   rows of its conservative window every setSphereStep-th (2), coarser where the window
///   is wide (setSphereSamples), and in each row every second pixel (of the centre's
///   parity), the count scaled by the samples' spacing. The rows' samples are contiguous in
///   structure-of-arrays copies of the cloud, eight at a time (SphereRowMoments). A box
///   over all points would be a strip of ground with a slice of the object, whose fit is a
///   gentle ramp where the sphere sees the object's face.
/// - **What lies beyond the gate, by side.** Below the plane nothing stands on the ground:
///   a point there beyond the gate is the floor seen through depth noise at a grazing
///   angle, or a dip, so it takes a box among the points beyond the gate below the plane
///   (a second layer of the table; setBelowPlaneBoxes). Above it stand the objects: a point
///   there first takes a coarse sphere (about 5 rows), and where that rejects it beyond
///   doubt (an object's face: setDecisiveRejection) that is its answer; else the sampled
///   sphere decides. Both are refined like the others where a label changes.
/// - **One box per cell.** The pixels of a 2 x 2 cell share the box of the first of them in
///   index order that needs it: boxes are 7-30 pixels wide at Table 2's r, so a pixel's
///   shift changes them by a few per cent. A box at least setWideBoxShare (8) pixels from
///   its centre to each edge also stands for the other cells of its 4 x 4 pixel block (the
///   first box of the block, for the points on its surface): a shift of at most 3 pixels.
///   Spheres are not shared (a cell on a flat top's rim would take the answer of a pixel on
///   the top and join it to the floor).
///
/// Work buffers persist between calls: frames of one size allocate nothing.
template <typename PointT>
class BoxLocalSurfaceEstimation : public pcl::Feature<PointT, pcl::Normal> {
 public:
  using Ptr = pcl::shared_ptr<BoxLocalSurfaceEstimation<PointT>>;
  using ConstPtr = pcl::shared_ptr<const BoxLocalSurfaceEstimation<PointT>>;
  using PointCloudOut = typename pcl::Feature<PointT, pcl::Normal>::PointCloudOut;

  BoxLocalSurfaceEstimation();

  /// n_neighbors: a point with fewer (estimated) neighbours gets no normal (NaN).
  void setMinNeighbours(int min_neighbours) { min_neighbours_ = min_neighbours; }
  /// The distance from the plane along the ray beyond which a point is no neighbour of a
  /// point within it; <= 0 takes the search radius r (Eq. 10's own cut).
  void setDepthGate(float gate) { gate_ = gate; }
  /// Box half widths as a share of those of the disk's image (default 0.75; 0.866 gives a
  /// square of the disk's second moments, whose corners reach 1.22 r).
  void setBoxSide(double side) { box_side_ = side; }
  /// P_valid (Eq. 10's domain); without it every finite point counts.
  void setSurfaceIndices(const pcl::IndicesConstPtr& indices) { surface_indices_ = indices; }
  void setProjection(const OrganizedProjection& projection) { projection_ = projection; }
  /// The global ground plane: the surface the box is shaped on and the gate measured from.
  void setGroundPlane(const GroundPlane& plane) { plane_ = plane; }
  /// Every step-th row of a sphere's window, every second pixel of a row (1: every pixel).
  void setSphereStep(int step) { sphere_step_ = std::max(1, step); }
  /// A sphere takes at most about this many rows from its centre to its window's edge
  /// (default 12: 25 rows a sphere; 0 = every sphere_step-th row whatever the window). On
  /// a 640x480 mOSD frame the 7k spheres' windows are 60-80 pixels wide.
  void setSphereSamples(int per_half) { sphere_samples_ = std::max(0, per_half); }
  /// Points more than this above the plane take their own sphere, not their cell's box (0 =
  /// off, the default): a box on the floor smooths a hose lying on it into the floor's
  /// plane, where the raised rule (RaisedRule) needs the hose's own tilted normal.
  void setRaisedHeight(float height) { raised_height_ = height; }
  /// Threads for one call (0 = one per hardware thread; default 1). The input is cut into
  /// runs of whole 4 x 4 block rows, so every cell's and block's box is still that of its
  /// first pixel in index order: the output is the same bit for bit whatever the number.
  void setNumberOfThreads(unsigned int threads) { threads_ = threads; }
  /// Points beyond the gate below the plane take a box among their like (default true);
  /// false: their sampled spheres, as above the plane.
  void setBelowPlaneBoxes(bool below_boxes) { below_boxes_ = below_boxes; }
  /// The first box of a 4 x 4 pixel block stands for the block's other cells when both its
  /// half widths are at least this many pixels (default 8; 0 = every cell its own box).
  void setWideBoxShare(float half_width_px) { wide_box_px_ = half_width_px; }
  /// A point beyond the gate above the plane whose coarse sphere gives |m . n| < rho or
  /// kappa > kappa keeps that answer instead of taking the sampled sphere; the pipeline
  /// sets values well inside Eqs. 14 and 16's rejections (rho < 0 = off, the default).
  void setDecisiveRejection(float rho, float kappa) {
    decisive_rho_ = rho;
    decisive_kappa_ = kappa;
  }
  /// Boxes (at most one per 2 x 2 cell) and spheres computed in the last compute.
  std::size_t getBoxCount() const { return box_count_; }
  std::size_t getSphereCount() const { return sphere_count_; }
  /// Of those, the coarse spheres that rejected their point beyond doubt.
  std::size_t getDecisiveCount() const { return decisive_count_; }

  /// As LocalSurfaceEstimation::computeAligned: one normal (and count) per input point.
  void computeAligned(pcl::PointCloud<pcl::Normal>& normals,
                      std::vector<std::uint32_t>* counts = nullptr);
  /// After computeAligned on the same input: each of `points` that took its cell's box gets
  /// its own sampled sphere instead, and each that took a sampled sphere gets Eq. 10's sphere
  /// exactly (every pixel of its window), written into the aligned outputs and appended to
  /// `refined`; a point is refined once. For the points where a label may change: a box
  /// smooths the foot of an obstacle into the floor beside it, and a sampled sphere near the
  /// camera (every third or fourth row) misjudges a narrow face.
  void refineWithSpheres(const pcl::Indices& points, pcl::PointCloud<pcl::Normal>& normals,
                         std::vector<std::uint32_t>& counts, pcl::Indices& refined);

 protected:
  bool initCompute() override;
  void computeFeature(PointCloudOut& output) override;

 private:
  static constexpr int kCell = 2;       ///< pixels per cell side
  static constexpr int kBlock = 4;      ///< pixels per side of the block a wide box serves
  static constexpr int kChannels = 10;  ///< n, x, y, z, xx, xy, xz, yy, yz, zz
  /// The table's layers: the points within the gate, those beyond it below the plane.
  static constexpr int kMaxLayers = 2;
  /// With two layers, an entry's last value: the count of the points beyond the gate above
  /// the plane (for the count of a box below it).
  static constexpr std::size_t kAboveCount = kMaxLayers * kChannels;
  std::size_t entrySize() const {
    return static_cast<std::size_t>(layers_) * kChannels + (layers_ > 1 ? 1 : 0);
  }
  /// Rows from a coarse sphere's centre to its window's edge (setDecisiveRejection).
  static constexpr int kDecisiveSamples = 2;
  /// valid_ per pixel.
  enum State : std::uint8_t { kNone = 0, kAboveGate = 1, kBelowGate = 2, kWithinGate = 3 };

  struct Answer {
    pcl::Normal normal;
    std::uint32_t count = 0;
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();  ///< of the box's points
    float half_width = 0.0F;                         ///< [pixels] the box's smaller half width
  };
  static constexpr float kOnSurface = 0.5F;  ///< share of the gate: on the box's surface

  void buildTables();
  /// soa_x_, soa_y_, soa_z_ from the valid points.
  void buildSphereCopies();
  /// How far p lies off the plane (normal m through `on`) along p's ray: |m . (p - on)| /
  /// |m . ray| (grazing views count as 0.05), the depth error that would put it there.
  float offAlongRay(const Eigen::Vector3f& p, const Eigen::Vector3f& m,
                    const Eigen::Vector3f& on) const {
    const Eigen::Vector3f ray = p - camera_centre_;
    const float length = ray.norm();
    const float along = std::max(0.05F * length, std::abs(m.dot(ray)));
    return std::abs(m.dot(p - on)) * length / along;
  }
  /// The same from the global plane.
  float rayDistance(const Eigen::Vector3f& p) const {
    return offAlongRay(p, plane_.normal, -plane_.d * plane_.normal);
  }
  /// The box of point i among the points of a layer (0 within the gate, 1 below it).
  void estimateBox(pcl::index_t i, Answer& answer, int layer) const;
  bool rejectsBeyondDoubt(const Answer& answer) const {
    return std::isfinite(answer.normal.normal_x) &&
           (std::abs(answer.normal.getNormalVector3fMap().dot(plane_.normal)) < decisive_rho_ ||
            answer.normal.curvature > decisive_kappa_);
  }
  /// Eq. 10's sphere of point i over every step-th row of its window (at least min_step,
  /// coarser beyond samples_per_half rows from the centre; 0 = never) and every second
  /// pixel of a row (every one at step 1).
  void estimateSphere(pcl::index_t i, Answer& answer, int min_step, int samples_per_half) const;
  void estimateSampledSphere(pcl::index_t i, Answer& answer) const {
    estimateSphere(i, answer, sphere_step_, sphere_samples_);
  }
  template <typename Write>
  void estimateAll(Write write);

  int min_neighbours_ = 30;
  float gate_ = 0.0F;
  double box_side_ = 0.75;
  int sphere_step_ = 2;
  int sphere_samples_ = 12;
  pcl::IndicesConstPtr surface_indices_;
  OrganizedProjection projection_;
  GroundPlane plane_;
  float raised_height_ = 0.0F;
  bool below_boxes_ = true;
  float wide_box_px_ = 8.0F;
  float decisive_rho_ = -1.0F, decisive_kappa_ = 0.0F;
  std::size_t box_count_ = 0, sphere_count_ = 0, decisive_count_ = 0;
  unsigned int threads_ = 1;
  ThreadTeam team_;                                          ///< kept for the next frame
  std::array<std::size_t, kMaxThreadTeam + 1> run_start_{};  ///< k where each thread's run starts
  std::array<std::size_t, kMaxThreadTeam> run_boxes_{}, run_spheres_{}, run_decisive_{};

  // Per-frame state, reused across frames.
  std::vector<std::uint8_t> valid_;  ///< per pixel, a State
  /// Per row, the x (y, z) of its even columns, then of its odd ones; kFar where not valid.
  std::vector<float> soa_x_, soa_y_, soa_z_;
  std::vector<double> table_;             ///< (cells_u + 1) x (cells_v + 1) x entrySize()
  std::vector<double> row_;               ///< one row of cells' sums while building
  std::vector<Answer> answers_;           ///< per cell and layer: its box
  std::vector<std::uint8_t> done_;        ///< per cell: bit l, its box of layer l answered
  std::vector<Answer> block_answers_;     ///< per 4 x 4 block and layer: its first box
  std::vector<std::uint8_t> block_done_;  ///< per block: bit l, that box of layer l set
  int blocks_u_ = 0;
  int layers_ = 1;  ///< in this frame's table: 2 when points lie below
  /// Per point, what refineWithSpheres would do: nothing (kFinal: no answer, or refined
  /// already), take a sampled sphere (kBoxed), or the exact one (kSampled).
  enum Refinement : std::uint8_t { kFinal = 0, kBoxed = 1, kSampled = 2 };
  std::vector<std::uint8_t> refinement_;
  int cells_u_ = 0, cells_v_ = 0;
  float gate_used_ = 0.0F;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3f camera_centre_ = Eigen::Vector3f::Zero();  ///< cloud frame
  Eigen::Vector3f tangent_u_ = Eigen::Vector3f::UnitX();     ///< plane basis, camera frame
  Eigen::Vector3f tangent_v_ = Eigen::Vector3f::UnitY();
};

}  // namespace pcl_greenseg
