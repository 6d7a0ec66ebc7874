#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include <pcl/point_cloud.h>
#include <Eigen/Geometry>

#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/segmentation/column_scan_segmentation.h"
#include "pcl_greenseg/segmentation/greenseg_result.h"

namespace pcl_greenseg {

/// What labels a frame. Every method sees the same Eq. 1 transform and Eq. 2 / Table 2
/// range filters, so their labels are comparable point for point.
enum class Method {
  kGreenSeg,             ///< base stage + verification (Sec. 3.2): the paper's "Ours"
  kBase,                 ///< the base stage alone (Eqs. 1-8): "Base" as Sec. 3.2.2 writes it
  kColumnScan,           ///< Intel's column scan: the baseline the paper's tables measured
  kSacPlane,             ///< pcl::SACSegmentation, perpendicular plane (a PCL user's first try)
  kOrganizedMultiPlane,  ///< pcl::OrganizedMultiPlaneSegmentation, largest level plane
};

/// "greenseg", "base", "column_scan", "sac_plane", "organized_multiplane".
std::string toString(Method method);
bool fromString(const std::string& text, Method& out);
/// The names above, comma-separated (for help texts and errors).
std::string methodNames();

/// The whole of GreenSeg on one frame, composed from the stage classes:
/// Eq. 1 transform -> RangeFilter (Eq. 2) -> GroundPlaneFitter (Eqs. 3-8) ->
/// LocalSurfaceEstimation (10-12, 15) -> NormalConsistencyFilter (13-14) ->
/// CurvatureFilter (16) -> SeededRegionGrowing (17-19) -> LabelFuser (20-21).
///
/// Input frames: with setExtrinsics() the input is in the camera's optical frame and is
/// brought into base_link by Eq. 1; without it the input is already in base_link, and
/// setCameraPose() tells where the camera was (for the camera-depth filters). With neither,
/// the Table 2 distance limits apply to the Euclidean distance from the base_link origin.
///
/// Neighbourhoods (parameter `search`): organized input with a pinhole pixel grid takes the
/// organized fast path (OrganizedLocalSurfaceEstimation, OrganizedSeededRegionGrowing),
/// anything else the voxel path (VoxelLocalSurfaceEstimation, VoxelSeededRegionGrowing);
/// search = kdtree is the exact reference for any cloud. The pipeline keeps its work buffers
/// between frames, so one pipeline object serves one thread; copies get buffers of their own.
class GreenSegPipeline {
 public:
  explicit GreenSegPipeline(const GreenSegParameters& parameters = GreenSegParameters(),
                            Method method = Method::kGreenSeg);
  ~GreenSegPipeline();
  GreenSegPipeline(const GreenSegPipeline& other);
  GreenSegPipeline& operator=(const GreenSegPipeline& other);

  /// Throws std::invalid_argument with validate()'s message when the parameters are invalid.
  void setParameters(const GreenSegParameters& parameters);
  const GreenSegParameters& getParameters() const { return parameters_; }
  void setMethod(Method method) { method_ = method; }
  Method getMethod() const { return method_; }
  /// Method::kColumnScan's own parameters; without them it takes the Table 2 values of
  /// the pipeline's parameters (ColumnScanParameters::fromTable2), as the paper ran it.
  void setColumnScanParameters(const ColumnScanParameters& parameters);
  void clearColumnScanParameters() { column_scan_.reset(); }

  /// camera (optical) -> base_link, p_base = R p + t.
  void setExtrinsics(const Eigen::Isometry3f& camera_to_base) { extrinsics_ = camera_to_base; }
  void clearExtrinsics() { extrinsics_.reset(); }
  void setCameraPose(const Eigen::Isometry3f& camera_to_base) { camera_pose_ = camera_to_base; }
  void clearCameraPose() { camera_pose_.reset(); }

  /// Runs one frame. Any point type with x y z; its other fields are not read. Throws
  /// std::runtime_error when search = organized and the cloud has no pinhole pixel grid, or
  /// when column_scan / organized_multiplane get an unorganized cloud.
  template <typename PointInT>
  void compute(const pcl::PointCloud<PointInT>& input, GreenSegResult& result) const;

  /// The heap a first frame of `points` points takes on this pipeline's parameters, the
  /// result's buffers and the pipeline's own together, rounded up: measured on the bundled
  /// frames (docs/speed.md, "First frames"; test FirstFrame.*). For prefaultProcessHeap, so
  /// that a program can fault a first frame's memory in before its first frame.
  std::size_t firstFrameHeapBytes(std::size_t points) const;

 private:
  struct Workspace;

  /// Everything after Eq. 1; `transform_ms` is what Eq. 1 took.
  void run(GreenSegResult& result, double transform_ms) const;
  /// decimation > 1 on an organized cloud, after Eq. 2: Eqs. 3-21 on the lattice of every
  /// S-th pixel, Eq. 6 on every pixel with the lattice's plane, and the lattice's
  /// verification carried to the base ground by LabelUpsampler.
  void runDecimated(GreenSegResult& result) const;
  /// What the lattice runs with: the counts that are thresholds divided by S^2.
  static GreenSegParameters latticeParameters(const GreenSegParameters& parameters);
  bool chooseOrganized(GreenSegResult& result) const;
  /// Eqs. 14 and 16 over the base ground: P_ground^kappa and the counts.
  void filterCandidates(GreenSegResult& result) const;
  /// Eqs. 14 and 16 for `points` alone (their state kept per point); those that pass both
  /// are appended to `kept`. Returns how many pass Eq. 14. Takes the filters' plane and
  /// thresholds as the frame's filterCandidates set them, so it runs after it.
  std::size_t decideCandidates(const GreenSegResult& result, const pcl::Indices& points,
                               pcl::Indices& kept) const;
  /// P_ground^kappa and the counts from the states decideCandidates kept.
  void collectCandidates(GreenSegResult& result) const;
  /// halo_tolerance > 0: the rejected base ground that passes on its own surface.
  void findHalo(GreenSegResult& result, bool organized) const;
  /// density_fill > 0 on the lattice path: the Sec. 3.2.1 sparse test at each point's own
  /// threshold (the organized estimator applies it itself, exactly).
  void applyDensityThreshold(GreenSegResult& result, const pcl::Indices& points) const;
  /// The box path (box_boundary > 0): the points on both sides of a label change take finer
  /// spheres, where a box would smooth an obstacle's foot into the floor and a sampled
  /// sphere misjudge a narrow face.
  void refineBoxBoundary(GreenSegResult& result) const;
  /// On a lattice (decimation > 1): the rejected base ground whose lattice sphere is thin
  /// takes its sphere on the full-resolution cloud (FullResolutionSphereRefinement) and
  /// is decided again. `decided`: the candidates' states are already those of the frame.
  void refineOnFullResolution(GreenSegResult& result, bool decided) const;
  /// search = box: how far inside Eqs. 14 and 16's rejections a coarse sphere must lie to
  /// answer a point beyond the gate (BoxLocalSurfaceEstimation::setDecisiveRejection).
  static constexpr double kDecisiveRhoMargin = 0.2, kDecisiveKappaMargin = 0.03;
  /// decimation_boundary: rows a pixel's own sphere sums from its centre to its window's
  /// edge at most (LabelUpsampler::BoundaryTest::rows_per_half; the box path's 12).
  static constexpr int kBoundaryRowsPerHalf = 12;
  /// decimation_boundary: every second column of those rows, as the box path's sampled
  /// spheres (LabelUpsampler::BoundaryTest::column_step): the greenhouse transfer took
  /// 8.8-11.0 ms instead of 11.2-14.1 (bench), the turn trials missed 11,398 of 1,764,399
  /// obstacle points against 11,366 (box_passes 2).
  static constexpr int kBoundaryColumnStep = 2;
  /// decimation_boundary: a sample that is not ground tests a pixel only within this many r
  /// of it (LabelUpsampler::BoundaryTest::reach): a greenhouse frame took 2.0-3.4 ms less
  /// (bench), the trials' missed obstacles and mean IoU moved by at most 0.01 points and
  /// 0.0013, the learn frames' scores not at all (docs/decimation.md).
  static constexpr float kBoundaryReach = 2.0F;
  /// Eqs. 10-19 on the organized path or the kd-tree reference.
  void verify(GreenSegResult& result, bool organized) const;
  void fuse(GreenSegResult& result) const;
  /// The comparison methods (column scan, PCL's plane segmentations) after Eq. 2.
  void runComparator(GreenSegResult& result) const;

  GreenSegParameters parameters_;
  Method method_;
  std::optional<Eigen::Isometry3f> extrinsics_;
  std::optional<Eigen::Isometry3f> camera_pose_;
  std::optional<ColumnScanParameters> column_scan_;
  std::unique_ptr<Workspace> workspace_;  ///< buffers reused frame to frame (not shared)
};

}  // namespace pcl_greenseg
