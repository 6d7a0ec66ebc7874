#include "pcl_greenseg/segmentation/greenseg_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include <pcl/common/point_tests.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/common/process_heap.h"
#include "pcl_greenseg/features/box_local_surface_estimation.h"
#include "pcl_greenseg/features/full_resolution_sphere_refinement.h"
#include "pcl_greenseg/features/halo_surface_refinement.h"
#include "pcl_greenseg/features/lattice_local_surface_estimation.h"
#include "pcl_greenseg/features/local_surface_estimation.h"
#include "pcl_greenseg/features/organized_local_surface_estimation.h"
#include "pcl_greenseg/features/organized_projection.h"
#include "pcl_greenseg/features/voxel_local_surface_estimation.h"
#include "pcl_greenseg/filters/curvature_filter.h"
#include "pcl_greenseg/filters/normal_consistency_filter.h"
#include "pcl_greenseg/filters/range_filter.h"
#include "pcl_greenseg/segmentation/ground_plane_fitter.h"
#include "pcl_greenseg/segmentation/impl/greenseg_pipeline.hpp"
#include "pcl_greenseg/segmentation/label_fuser.h"
#include "pcl_greenseg/segmentation/label_upsampler.h"
#include "pcl_greenseg/segmentation/organized_multi_plane_ground_segmentation.h"
#include "pcl_greenseg/segmentation/organized_seeded_region_growing.h"
#include "pcl_greenseg/segmentation/sac_plane_ground_segmentation.h"
#include "pcl_greenseg/segmentation/seeded_region_growing.h"
#include "pcl_greenseg/segmentation/voxel_seeded_region_growing.h"

namespace pcl_greenseg {

namespace {

using Point = pcl::PointXYZL;
using Clock = std::chrono::steady_clock;

class StageClock {
 public:
  explicit StageClock(GreenSegResult& result) : result_(result), start_(Clock::now()) {}
  void lap(const char* stage) {
    const auto now = Clock::now();
    add(stage, std::chrono::duration<double, std::milli>(now - start_).count());
    start_ = now;
  }
  /// `ms` more for `stage`: a stage that runs twice (decimation: on the lattice, then on
  /// every pixel) keeps one entry, the sum.
  void add(const char* stage, double ms) {
    result_.total_ms += ms;
    for (auto& timing : result_.timings) {
      if (timing.stage == stage) {
        timing.ms += ms;
        return;
      }
    }
    result_.timings.push_back({stage, ms});
  }
  void restart() { start_ = Clock::now(); }

 private:
  GreenSegResult& result_;
  Clock::time_point start_;
};

/// The set-up both local-surface estimators share.
template <typename Surface, typename Workspace>
void estimateSurface(Surface& surface, Workspace& ws, const GreenSegParameters& p,
                     GreenSegResult& result) {
  surface.setInputCloud(result.cloud);
  surface.setIndices(ws.base_ground);
  surface.setSurfaceIndices(ws.valid);
  surface.setRadiusSearch(p.r_neighbors);
  surface.computeAligned(*result.normals, &result.neighbours);
}

/// The set-up both region growers share.
template <typename Growing, typename Workspace>
void growRegion(Growing& growing, Workspace& ws, const GreenSegParameters& p,
                GreenSegResult& result) {
  growing.setParameters(p);
  growing.setInputCloud(result.cloud);
  growing.setIndices(ws.kappa_candidates);
  growing.setInputNormals(result.normals);
  growing.setGroundPlane(result.plane);
  growing.segment(ws.region);
  result.seed = growing.getSeedIndex();
  result.region_points = ws.region.indices.size();
}

/// The set-up both PCL plane comparators share: a plane over P_valid, then labels.
template <typename Segmentation, typename Workspace>
void segmentPlane(Segmentation& segmentation, Workspace& ws, const GreenSegParameters& p,
                  GreenSegResult& result) {
  segmentation.setParameters(p);
  segmentation.setInputCloud(result.cloud);
  segmentation.setIndices(ws.valid);
  result.plane_found = segmentation.segment(ws.inliers, ws.coefficients);
  result.plane = segmentation.getPlane();
  segmentation.applyLabels(*result.cloud);
}

constexpr std::pair<Method, const char*> kMethodNames[] = {
    {Method::kGreenSeg, "greenseg"},
    {Method::kBase, "base"},
    {Method::kColumnScan, "column_scan"},
    {Method::kSacPlane, "sac_plane"},
    {Method::kOrganizedMultiPlane, "organized_multiplane"},
};

}  // namespace

std::string toString(Method method) {
  for (const auto& [m, name] : kMethodNames)
    if (m == method) return name;
  return "unknown";
}

bool fromString(const std::string& text, Method& out) {
  for (const auto& [m, name] : kMethodNames) {
    if (text == name) {
      out = m;
      return true;
    }
  }
  return false;
}

std::string methodNames() {
  std::string names;
  for (const auto& entry : kMethodNames)
    names += (names.empty() ? "" : ", ") + std::string(entry.second);
  return names;
}

struct GreenSegPipeline::Workspace {
  RangeFilter<Point> range_filter;
  GroundPlaneFitter<Point> fitter;
  pcl::IndicesPtr valid = pcl::make_shared<pcl::Indices>();
  pcl::IndicesPtr base_ground = pcl::make_shared<pcl::Indices>();
  pcl::IndicesPtr kappa_candidates = pcl::make_shared<pcl::Indices>();
  pcl::IndicesPtr halo_points = pcl::make_shared<pcl::Indices>();
  std::vector<std::uint8_t> boundary_state;  ///< per pixel: the box path's boundary pass
  std::vector<std::uint8_t> boundary_rows, boundary_near;  ///< its states ORed over squares
  pcl::Indices boundary;
  pcl::IndicesPtr refined = pcl::make_shared<pcl::Indices>();
  pcl::Indices refined_kept;
  std::vector<std::uint8_t> candidate_state;  ///< per base ground point: Eqs. 14 and 16 passed
  pcl::Indices halo_rescued;
  pcl::PointIndices inliers;
  pcl::PointIndices region;
  pcl::ModelCoefficients coefficients;
  OrganizedProjection projection;
  OrganizedLocalSurfaceEstimation<Point> organized_surface;
  LatticeLocalSurfaceEstimation<Point> lattice_surface;
  BoxLocalSurfaceEstimation<Point> box_surface;
  VoxelLocalSurfaceEstimation<Point> voxel_surface;
  VoxelSeededRegionGrowing<Point> voxel_growing;
  OrganizedSeededRegionGrowing<Point> organized_growing;
  HaloSurfaceRefinement<Point> halo;
  NormalConsistencyFilter<Point> rho_filter;
  CurvatureFilter<Point> kappa_filter;
  LabelFuser<Point> fuser;
  ColumnScanSegmentation<Point> column_scan;
  std::vector<ColumnScanLabel> column_labels;
  std::vector<float> column_confidences;
  SacPlaneGroundSegmentation<Point> sac_plane;
  OrganizedMultiPlaneGroundSegmentation<Point> multiplane;
  // decimation > 1:
  std::unique_ptr<GreenSegPipeline> lattice;  ///< runs Eqs. 3-21 on the lattice
  pcl::PointCloud<Point> lattice_cloud;
  GreenSegResult lattice_result;
  LabelUpsampler<Point> upsampler;
  std::vector<std::uint8_t> valid_mask;  ///< per pixel: in P_valid (Eq. 2)
  /// On a lattice: the full-resolution cloud and P_valid (none otherwise), the lattice's
  /// thin spheres taken on it.
  FullResolutionSphereRefinement<Point> full_sphere;
};

GreenSegPipeline::GreenSegPipeline(const GreenSegParameters& parameters, Method method)
    : method_(method), workspace_(std::make_unique<Workspace>()) {
  setParameters(parameters);
}

GreenSegPipeline::~GreenSegPipeline() = default;

GreenSegPipeline::GreenSegPipeline(const GreenSegPipeline& other)
    : parameters_(other.parameters_),
      method_(other.method_),
      extrinsics_(other.extrinsics_),
      camera_pose_(other.camera_pose_),
      column_scan_(other.column_scan_),
      workspace_(std::make_unique<Workspace>()) {}

GreenSegPipeline& GreenSegPipeline::operator=(const GreenSegPipeline& other) {
  if (this != &other) {
    parameters_ = other.parameters_;
    method_ = other.method_;
    extrinsics_ = other.extrinsics_;
    camera_pose_ = other.camera_pose_;
    column_scan_ = other.column_scan_;
  }
  return *this;
}

void GreenSegPipeline::setColumnScanParameters(const ColumnScanParameters& parameters) {
  const std::string problem = validate(parameters);
  if (!problem.empty()) throw std::invalid_argument(problem);
  column_scan_ = parameters;
}

void GreenSegPipeline::setParameters(const GreenSegParameters& parameters) {
  const std::string problem = validate(parameters);
  if (!problem.empty()) throw std::invalid_argument(problem);
  parameters_ = parameters;
}

std::size_t GreenSegPipeline::firstFrameHeapBytes(std::size_t points) const {
  // Bytes a point, from the page faults of a first frame after prefaultProcessHeap (they
  // stop falling at about 130 for -realtime and 260 for the exact path, on learn0 and the
  // greenhouse): a fifth more for what the held-out frames may add.
  const bool decimated = parameters_.decimation > 1;
  const std::size_t per_point = decimated ? 160 : 320;
  return points * per_point;
}

bool GreenSegPipeline::chooseOrganized(GreenSegResult& result) const {
  auto& ws = *workspace_;
  result.search_note.clear();
  if (parameters_.search == SearchMethod::kKdTree || parameters_.search == SearchMethod::kVoxel)
    return false;
  // The camera's pose in the cloud's frame: the Eq. 1 extrinsics, else the stated camera
  // pose, else the cloud is taken to be in the camera frame.
  const Eigen::Isometry3f camera =
      extrinsics_ ? *extrinsics_ : camera_pose_.value_or(Eigen::Isometry3f::Identity());
  std::string why;
  if (ws.projection.fit(*result.cloud, *ws.valid, camera, &why)) return true;
  // Nobody said where the camera was: an organized cloud already in base_link (a written
  // result, a ROS cloud) carries it in its VIEWPOINT, or else in its pixel grid itself.
  if (!extrinsics_ && !camera_pose_) {
    const auto& cloud = *result.cloud;
    Eigen::Isometry3f viewpoint = Eigen::Isometry3f::Identity();
    viewpoint.linear() = cloud.sensor_orientation_.normalized().toRotationMatrix();
    viewpoint.translation() = cloud.sensor_origin_.head<3>();
    std::string ignored;
    if (!viewpoint.isApprox(Eigen::Isometry3f::Identity()) &&
        ws.projection.fit(cloud, *ws.valid, viewpoint, &ignored))
      return true;
    Eigen::Isometry3f measured;
    if (OrganizedProjection::estimateCameraPose(cloud, *ws.valid, measured) &&
        ws.projection.fit(cloud, *ws.valid, measured, &ignored))
      return true;
  }
  if (parameters_.search == SearchMethod::kOrganized ||
      parameters_.search == SearchMethod::kLattice || parameters_.search == SearchMethod::kBox)
    throw std::runtime_error("search " + toString(parameters_.search) + ": " + why);
  result.search_note = why;
  return false;
}

void GreenSegPipeline::run(GreenSegResult& result, double transform_ms) const {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  auto& ws = *workspace_;
  const auto& p = parameters_;
  auto cloud = result.cloud;
  const std::size_t n = cloud->size();
  result.timings.clear();
  result.total_ms = 0.0;
  result.obstacle_indices.clear();
  result.plane_found = false;
  result.plane = GroundPlane();
  result.seed = -1;
  result.valid_points = result.base_ground_points = result.rho_candidates = 0;
  result.kappa_candidates = result.region_points = result.exact_points = 0;
  result.label_counts.fill(0);
  result.search.clear();
  result.search_note.clear();
  result.method = toString(method_);
  const bool decimated = method_ == Method::kGreenSeg && p.decimation > 1 && cloud->height > 1 &&
                         p.search != SearchMethod::kKdTree && p.search != SearchMethod::kVoxel;
  // Every path writes one normal, rho and |N_i| per point: a first frame's blocks are
  // advised for huge pages before anything writes them (process_heap.h).
  reserveOnHugePages(result.normals->points, n);
  reserveOnHugePages(result.rho, n);
  reserveOnHugePages(result.neighbours, n);
  if (!decimated) result.rho.assign(n, kNaN);  // the upsampler writes every pixel's itself
  // No local surface for a point the verification stage does not reach; when it runs, its
  // estimator writes every point's (one pass over the frame instead of two).
  const auto noSurface = [&result, &cloud, n]() {
    result.neighbours.assign(n, 0);
    pcl::Normal none;
    none.normal_x = none.normal_y = none.normal_z = none.curvature = kNaN;
    result.normals->resize(n);
    std::fill(result.normals->begin(), result.normals->end(), none);
    result.normals->width = cloud->width;
    result.normals->height = cloud->height;
  };
  const auto countLabels = [&result, &cloud]() {
    for (const auto& point : *cloud) ++result.label_counts[toValue(labelFromValue(point.label))];
  };
  result.timings.push_back({"transform", transform_ms});
  result.total_ms = transform_ms;
  StageClock clock(result);

  if (method_ == Method::kColumnScan) {
    // Intel's node filters nothing before its scan (its own min_distance_to_ego aside):
    // every point with coordinates is the column scan's.
    ws.valid->clear();
    for (std::size_t i = 0; i < cloud->size(); ++i)
      if (pcl::isFinite((*cloud)[i])) ws.valid->push_back(static_cast<pcl::index_t>(i));
  } else {
    // Eq. 2 and the Table 2 distance limits.
    ws.range_filter.setParameters(p);
    const std::optional<Eigen::Isometry3f> pose = extrinsics_ ? extrinsics_ : camera_pose_;
    if (pose) {
      ws.range_filter.setCameraPose(*pose);
      ws.range_filter.setDistanceReference(p.distance_reference);
    } else {
      // From the base_link origin, whatever pose an earlier frame had.
      ws.range_filter.setCameraPose(Eigen::Isometry3f::Identity());
      ws.range_filter.setDistanceReference(DistanceReference::kRange);
    }
    ws.range_filter.setInputCloud(cloud);
    ws.range_filter.filter(*ws.valid);
  }
  result.valid_points = ws.valid->size();
  clock.lap("range_filter");

  if (method_ != Method::kGreenSeg && method_ != Method::kBase) {
    noSurface();
    runComparator(result);
    clock.lap(method_ == Method::kColumnScan ? "column_scan" : "plane_segmentation");
    for (const auto i : *ws.valid) {
      const Label label = labelFromValue((*cloud)[i].label);
      if (label == Label::kGround) ++result.base_ground_points;
      // The node's obstacle cloud: confidence > 0.9 only, not its "elevated" points.
      if (method_ == Method::kColumnScan ? ws.column_labels[i] == ColumnScanLabel::kObstacle
                                         : label == Label::kObstacle)
        result.obstacle_indices.push_back(i);
    }
    countLabels();
    return;
  }

  if (decimated) {
    runDecimated(result);
    countLabels();
    return;
  }

  // Eqs. 3-8.
  ws.fitter.setParameters(p);
  ws.fitter.setRefineOnSample(p.search == SearchMethod::kLattice || p.search == SearchMethod::kBox);
  ws.fitter.setInputCloud(cloud);
  ws.fitter.setIndices(ws.valid);
  result.plane_found = ws.fitter.segment(ws.inliers, ws.coefficients);
  result.plane = ws.fitter.getPlane();
  ws.fitter.applyLabels(*cloud);
  // Eq. 6's ground is the fitter's P_ground^(0), the same test in the same order.
  ws.base_ground->assign(ws.inliers.indices.begin(), ws.inliers.indices.end());
  result.base_ground_points = ws.base_ground->size();
  clock.lap("ground_plane");

  if (method_ != Method::kGreenSeg || ws.base_ground->empty()) {
    noSurface();
    for (const auto i : *ws.valid)  // Eq. 9
      if ((*cloud)[i].label == toValue(Label::kObstacle)) result.obstacle_indices.push_back(i);
  } else {
    const bool organized = chooseOrganized(result);
    if (organized)
      result.search = p.search == SearchMethod::kLattice || p.search == SearchMethod::kBox
                          ? toString(p.search)
                          : "organized";
    else
      result.search = p.search == SearchMethod::kKdTree ? "kdtree" : "voxel";
    clock.lap("projection");
    verify(result, organized);  // times its own stages
    StageClock fusion_clock(result);
    fuse(result);
    fusion_clock.lap("fusion");
  }
  countLabels();
}
GreenSegParameters GreenSegPipeline::latticeParameters(const GreenSegParameters& parameters) {
  GreenSegParameters p = parameters;
  const int share = p.decimation * p.decimation;  // of the pixels a lattice sphere holds
  p.n_neighbors = std::max(1, (p.n_neighbors + share - 1) / share);
  p.min_component_points = std::max(1, (p.min_component_points + share - 1) / share);
  p.decimation = 1;
  return p;
}

void GreenSegPipeline::runDecimated(GreenSegResult& result) const {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  auto& ws = *workspace_;
  const auto& p = parameters_;
  auto& cloud = *result.cloud;
  const std::size_t n = cloud.size();
  const int S = p.decimation;
  StageClock clock(result);

  // The lattice: pixel (i, j) is pixel (S i, S j), NaN where Eq. 2 removed it, so that the
  // lattice's own Eq. 2 keeps exactly its share of P_valid.
  ws.valid_mask.assign(n, 0);
  for (const auto i : *ws.valid) ws.valid_mask[i] = 1;
  auto& lattice = ws.lattice_cloud;
  lattice.header = cloud.header;
  lattice.width = LabelUpsampler<Point>::latticeSize(cloud.width, S);
  lattice.height = LabelUpsampler<Point>::latticeSize(cloud.height, S);
  lattice.is_dense = false;
  lattice.sensor_origin_ = cloud.sensor_origin_;
  lattice.sensor_orientation_ = cloud.sensor_orientation_;
  lattice.resize(static_cast<std::size_t>(lattice.width) * lattice.height);
  Point missing;
  missing.x = missing.y = missing.z = kNaN;
  missing.label = 0;
  for (std::uint32_t j = 0; j < lattice.height; ++j) {
    const std::size_t row = static_cast<std::size_t>(j) * S * cloud.width;
    for (std::uint32_t i = 0; i < lattice.width; ++i) {
      const std::size_t source = row + static_cast<std::size_t>(i) * S;
      lattice[static_cast<std::size_t>(j) * lattice.width + i] =
          ws.valid_mask[source] != 0 ? cloud[source] : missing;
    }
  }
  clock.lap("decimation");

  if (!ws.lattice)
    ws.lattice = std::make_unique<GreenSegPipeline>(latticeParameters(p), method_);
  else
    ws.lattice->setParameters(latticeParameters(p));
  // The lattice is in base_link already; the camera is where Eq. 1 put it.
  ws.lattice->clearExtrinsics();
  auto& refinement = ws.lattice->workspace_->full_sphere;
  refinement.setFullResolution(cloud, ws.valid_mask, S);
  refinement.setRadius(static_cast<float>(p.r_neighbors));
  refinement.setMinNeighbours(
      neededNeighbours(p.n_neighbors, static_cast<float>(p.density_fill), 0.0F));
  refinement.setMaxLatticeRows(p.decimation_rows);
  const std::optional<Eigen::Isometry3f> pose = extrinsics_ ? extrinsics_ : camera_pose_;
  if (pose)
    ws.lattice->setCameraPose(*pose);
  else
    ws.lattice->clearCameraPose();
  auto& inner = ws.lattice_result;
  ws.lattice->compute(lattice, inner);
  // The lattice's own Eq. 1 is the identity: a copy of the lattice, counted as its making.
  for (const auto& timing : inner.timings)
    clock.add(timing.stage == "transform" ? "decimation" : timing.stage.c_str(), timing.ms);
  clock.restart();
  result.plane_found = inner.plane_found;
  result.plane = inner.plane;
  result.search = inner.search;
  result.search_note = inner.search_note;
  result.exact_points = inner.exact_points;
  result.rho_candidates = inner.rho_candidates;  // counted on the lattice
  result.kappa_candidates = inner.kappa_candidates;
  if (inner.seed >= 0) {
    const auto seed = static_cast<std::size_t>(inner.seed);
    result.seed = static_cast<pcl::index_t>((seed / lattice.width) * S * cloud.width +
                                            (seed % lattice.width) * S);
  }

  // Eq. 6 on every pixel against the lattice's plane, and the lattice's verification.
  LabelUpsampler<Point>::BaseTest base;
  base.plane = result.plane_found ? &result.plane : nullptr;
  base.h_ground = static_cast<float>(p.max_surface_height);
  base.robot_height = static_cast<float>(p.robot_height);
  base.reference = p.height_reference;
  ws.upsampler.setDecimation(S);
  LabelUpsampler<Point>::BoundaryTest boundary;
  auto& lattice_ws = *ws.lattice->workspace_;
  if (p.decimation_boundary > 0 && result.plane_found && lattice_ws.projection.valid() &&
      (inner.search == "box" || inner.search == "organized" || inner.search == "lattice")) {
    // The full-resolution model: the lattice's scaled by S.
    const OrganizedProjection& model = lattice_ws.projection;
    boundary.sphere = &lattice_ws.full_sphere;
    boundary.projection.set(S * model.fx(), S * model.fy(), S * model.cx(), S * model.cy(),
                            model.cloudToCamera().inverse(), S * model.residual());
    boundary.radius = static_cast<float>(p.r_neighbors);
    boundary.rho_min = static_cast<float>(p.rho_min);
    boundary.kappa_max = static_cast<float>(p.kappa_max);
    boundary.kappa_noise = static_cast<float>(p.kappa_noise);
    boundary.raised = RaisedRule::of(p);
    // Every k-th row of a tall window, as the box path samples its spheres: on learn0 the
    // transfer took 3.8 ms instead of 4.9 (bench), on the turn trials 0.002 % more missed
    // obstacles (11,883 of 1,764,399 points against 11,854).
    boundary.rows_per_half = kBoundaryRowsPerHalf;
    boundary.column_step = kBoundaryColumnStep;
    boundary.reach = kBoundaryReach * boundary.radius;
    boundary.ring = p.decimation_boundary >= 2;
  }
  ws.upsampler.setBoundaryTest(boundary);
  const auto counts = ws.upsampler.transfer(cloud, ws.valid_mask, base, inner, *result.normals,
                                            result.rho, result.neighbours, result.obstacle_indices);
  result.base_ground_points = counts.base_ground;
  result.region_points = counts.verified;
  clock.lap("upsampling");
}

void GreenSegPipeline::runComparator(GreenSegResult& result) const {
  auto& ws = *workspace_;
  auto& cloud = *result.cloud;
  if ((method_ == Method::kColumnScan || method_ == Method::kOrganizedMultiPlane) &&
      !cloud.isOrganized())
    throw std::runtime_error("method " + toString(method_) +
                             " needs an organized cloud (a depth image or an organized .pcd)");
  if (method_ == Method::kOrganizedMultiPlane) {
    const std::uint32_t side = ws.multiplane.minimumImageSide();
    if (cloud.width < side || cloud.height < side)
      throw std::runtime_error("method organized_multiplane needs an image of at least " +
                               std::to_string(side) + " x " + std::to_string(side) +
                               " pixels, this one is " + std::to_string(cloud.width) + " x " +
                               std::to_string(cloud.height));
  }
  switch (method_) {
    case Method::kColumnScan:
      ws.column_scan.setParameters(
          column_scan_.value_or(ColumnScanParameters::fromTable2(parameters_)));
      ws.column_scan.setInputCloud(result.cloud);
      ws.column_scan.setIndices(ws.valid);
      ws.column_scan.segment(ws.column_labels, ws.column_confidences);
      for (const auto i : *ws.valid) cloud[i].label = toValue(toLabel(ws.column_labels[i]));
      break;
    case Method::kSacPlane:
      segmentPlane(ws.sac_plane, ws, parameters_, result);
      break;
    case Method::kOrganizedMultiPlane:
      // OMPS runs in the camera frame when the camera is known (its depth-dependent
      // threshold reads z as depth); otherwise in the cloud's frame.
      if (const auto pose = extrinsics_ ? extrinsics_ : camera_pose_)
        ws.multiplane.setCameraPose(*pose);
      else
        ws.multiplane.clearCameraPose();
      segmentPlane(ws.multiplane, ws, parameters_, result);
      break;
    default:
      break;
  }
}

namespace {

/// The fewest neighbours any point can need (neededNeighbours): the lattice path estimates
/// normals down to it and applyDensityThreshold decides each point after.
int fewestNeededNeighbours(const GreenSegParameters& p) {
  return neededNeighbours(p.n_neighbors, static_cast<float>(p.density_fill), 0.0F);
}

/// The thresholds the organized and lattice paths decide labels by (Eqs. 13-16, 21).
template <typename Decisions>
Decisions decisionsOf(const GreenSegParameters& p) {
  Decisions decisions;
  decisions.n_neighbors = p.n_neighbors;
  decisions.rho_min = static_cast<float>(p.rho_min);
  decisions.kappa_max = static_cast<float>(p.kappa_max);
  decisions.kappa_noise = static_cast<float>(p.kappa_noise);
  return decisions;
}

/// near[i] = the OR of `states` over the square of side 2 reach + 1 around pixel i (clipped
/// to the image), by rows then by columns: one pass per offset, each a plain loop over a row
/// that the compiler vectorizes (no per-pixel window).
void orOverSquares(const std::vector<std::uint8_t>& states, int width, int height, int reach,
                   std::vector<std::uint8_t>& rows, std::vector<std::uint8_t>& near) {
  rows = states;
  near.resize(states.size());
  for (int v = 0; v < height; ++v) {
    const std::uint8_t* in = states.data() + static_cast<std::size_t>(v) * width;
    std::uint8_t* out = rows.data() + static_cast<std::size_t>(v) * width;
    for (int d = 1; d <= std::min(reach, width - 1); ++d) {
      for (int u = d; u < width; ++u) out[u] |= in[u - d];
      for (int u = 0; u + d < width; ++u) out[u] |= in[u + d];
    }
  }
  for (int v = 0; v < height; ++v) {
    std::uint8_t* out = near.data() + static_cast<std::size_t>(v) * width;
    const std::uint8_t* own = rows.data() + static_cast<std::size_t>(v) * width;
    std::copy_n(own, width, out);
    for (int y = std::max(0, v - reach); y <= std::min(height - 1, v + reach); ++y) {
      if (y == v) continue;
      const std::uint8_t* in = rows.data() + static_cast<std::size_t>(y) * width;
      for (int u = 0; u < width; ++u) out[u] |= in[u];
    }
  }
}

}  // namespace

void GreenSegPipeline::verify(GreenSegResult& result, bool organized) const {
  auto& ws = *workspace_;
  const auto& p = parameters_;
  StageClock clock(result);
  // Eqs. 10-12, 15 over the base ground, neighbourhoods from P_valid.
  if (organized && p.search == SearchMethod::kLattice) {
    auto& surface = ws.lattice_surface;
    auto decisions = decisionsOf<LatticeLocalSurfaceEstimation<Point>::Decisions>(p);
    decisions.n_neighbors = fewestNeededNeighbours(p);
    surface.setDecisions(decisions);
    surface.setProjection(ws.projection);
    surface.setGroundPlane(result.plane);
    estimateSurface(surface, ws, p, result);
    result.exact_points = surface.getSampledCount();
  } else if (organized && p.search == SearchMethod::kBox) {
    auto& surface = ws.box_surface;
    surface.setMinNeighbours(fewestNeededNeighbours(p));
    const RaisedRule raised = RaisedRule::of(p);  // its raised points take their own spheres
    surface.setRaisedHeight(raised.on() ? raised.height : 0.0F);
    // Beyond doubt: 20 degrees of tilt past Eq. 14's bound (45.6 degrees at Table 2's
    // rho_min), or kappa 0.03 past Eq. 16's; the point is refined exactly at a label change.
    surface.setDecisiveRejection(static_cast<float>(p.rho_min - kDecisiveRhoMargin),
                                 static_cast<float>(p.kappa_max + kDecisiveKappaMargin));
    surface.setNumberOfThreads(static_cast<unsigned int>(p.frame_threads));
    surface.setProjection(ws.projection);
    surface.setGroundPlane(result.plane);
    estimateSurface(surface, ws, p, result);
    result.exact_points = 0;
  } else if (organized) {
    auto& surface = ws.organized_surface;
    auto decisions = decisionsOf<OrganizedLocalSurfaceEstimation<Point>::Decisions>(p);
    decisions.density_fill = static_cast<float>(p.density_fill);  // exact per point
    decisions.raised = RaisedRule::of(p);
    surface.setDecisions(decisions);
    surface.setNumberOfThreads(static_cast<unsigned int>(p.frame_threads));
    surface.setProjection(ws.projection);
    surface.setGroundPlane(result.plane);
    estimateSurface(surface, ws, p, result);
    result.exact_points = surface.getExactCount();
  } else if (p.search != SearchMethod::kKdTree) {  // voxel, or auto without a pixel grid
    auto& surface = ws.voxel_surface;
    surface.setMinNeighbours(p.n_neighbors);
    estimateSurface(surface, ws, p, result);
  } else {
    LocalSurfaceEstimation<Point> surface;  // the reference: a kd-tree per frame
    surface.setMinNeighbours(p.n_neighbors);
    estimateSurface(surface, ws, p, result);
  }
  if (organized && (p.search == SearchMethod::kLattice || p.search == SearchMethod::kBox) &&
      p.density_fill > 0.0)
    applyDensityThreshold(result, *ws.base_ground);
  for (const auto i : *ws.base_ground)
    result.rho[i] = normalConsistency((*result.normals)[i], result.plane.normal);  // Eq. 13
  // The box path's boundary pass decides Eqs. 14 and 16 point by point as it refines.
  const bool boundary_pass = organized && p.search == SearchMethod::kBox && p.box_boundary > 0;
  if (boundary_pass) refineBoxBoundary(result);
  const bool full_resolution = organized && ws.full_sphere.enabled();
  if (full_resolution) refineOnFullResolution(result, boundary_pass);
  clock.lap("local_surface");
  if (p.halo_tolerance > 0.0) {
    findHalo(result, organized);
    clock.lap("halo");
  }
  if (boundary_pass || full_resolution)
    collectCandidates(result);
  else
    filterCandidates(result);
  clock.lap("filters");

  if (organized) {  // Eqs. 17-19
    ws.organized_growing.setProjection(ws.projection);
    ws.organized_growing.setFullResolution(ws.full_sphere.getFullCloud(),
                                           ws.full_sphere.getFullValid(),
                                           ws.full_sphere.getDecimation());
    growRegion(ws.organized_growing, ws, p, result);
  } else if (p.search != SearchMethod::kKdTree) {
    // Voxels of r_g / 2.5 (2 cm at Table 2's r_g) for the joins: about twelve in a disk of
    // r_g, where 1 cm voxels would have eighty to search.
    ws.voxel_growing.setVoxelSize(static_cast<float>(p.r_growing / 2.5));
    growRegion(ws.voxel_growing, ws, p, result);
  } else {
    SeededRegionGrowing<Point> growing;
    growRegion(growing, ws, p, result);
  }
  if (p.halo_tolerance > 0.0) {
    ws.halo.attach(ws.halo_rescued, ws.region);
    result.region_points = ws.region.indices.size();
  }
  clock.lap("region_growing");
}

void GreenSegPipeline::applyDensityThreshold(GreenSegResult& result,
                                             const pcl::Indices& points) const {
  auto& ws = *workspace_;
  const auto& p = parameters_;
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  // The lattice path estimated normals down to the fewest neighbours any point may need;
  // each point's own need follows from the samples its sphere can hold (neededNeighbours).
  const auto r = static_cast<float>(p.r_neighbors);
  for (const auto i : points) {
    auto& m = (*result.normals)[i];
    if (!std::isfinite(m.normal_x)) continue;
    const float expected = ws.projection.expectedNeighbours((*result.cloud)[i].getVector3fMap(),
                                                            result.plane.normal, r);
    const int needed =
        neededNeighbours(p.n_neighbors, static_cast<float>(p.density_fill), expected);
    if (result.neighbours[i] < static_cast<std::uint32_t>(needed))
      m.normal_x = m.normal_y = m.normal_z = m.curvature = kNaN;
  }
}

void GreenSegPipeline::refineBoxBoundary(GreenSegResult& result) const {
  auto& ws = *workspace_;
  const auto& p = parameters_;
  const int reach = p.box_boundary;
  if (reach <= 0) return;
  filterCandidates(result);  // the labels the boxes give
  const auto& cloud = *result.cloud;
  const auto width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  // What stands beside a candidate: an obstacle of the base stage, or base ground that a
  // normal of its own rejects (not the points without one: sparse, no surface to stand for).
  constexpr std::uint8_t kNone = 0, kCandidate = 1, kBlocker = 2;
  ws.boundary_state.assign(cloud.size(), kNone);
  for (const auto i : *ws.valid) {
    const auto label = cloud[i].label;
    const bool stands =
        label == toValue(Label::kObstacle) || label == toValue(Label::kAbove) ||
        (label == toValue(Label::kGround) && std::isfinite((*result.normals)[i].normal_x));
    ws.boundary_state[i] = stands ? kBlocker : kNone;
  }
  for (const auto i : *ws.kappa_candidates) ws.boundary_state[i] = kCandidate;
  // Calls `visit` with each pixel of the square of side 2 reach + 1 around i.
  const auto forSquare = [&](pcl::index_t i, auto visit) {
    const int u = static_cast<int>(i % width), v = static_cast<int>(i / width);
    for (int y = std::max(0, v - reach); y <= std::min(height - 1, v + reach); ++y)
      for (int x = std::max(0, u - reach); x <= std::min(width - 1, u + reach); ++x)
        if (visit(static_cast<pcl::index_t>(y * width + x))) return;
  };
  // Both sides of every label change: a candidate beside a blocker, a blocker beside a
  // candidate. A point that took a box takes a sampled sphere, one that took a sampled
  // sphere the exact one; each once (BoxLocalSurfaceEstimation::refineWithSpheres).
  const auto opposite = [](std::uint8_t state) {
    return state == kCandidate ? kBlocker : state == kBlocker ? kCandidate : kNone;
  };
  // The first side of every change at once: which states lie within reach of each pixel
  // (the states are bits: kCandidate 1, kBlocker 2).
  orOverSquares(ws.boundary_state, width, height, reach, ws.boundary_rows, ws.boundary_near);
  ws.boundary.clear();
  for (const auto i : *ws.base_ground)
    if (ws.boundary_near[i] & opposite(ws.boundary_state[i])) ws.boundary.push_back(i);
  // A point whose sphere turns it puts its neighbours on the other side in question in
  // turn: on until no sphere turns one (or box_passes rounds).
  for (int pass = 0; pass < p.box_passes && !ws.boundary.empty(); ++pass) {
    ws.refined->clear();
    ws.box_surface.refineWithSpheres(ws.boundary, *result.normals, result.neighbours, *ws.refined);
    if (p.density_fill > 0.0) applyDensityThreshold(result, *ws.refined);
    for (const auto i : *ws.refined)
      result.rho[i] = normalConsistency((*result.normals)[i], result.plane.normal);  // Eq. 13
    ws.refined_kept.clear();
    decideCandidates(result, *ws.refined, ws.refined_kept);  // Eqs. 14, 16 on these alone
    for (const auto i : *ws.refined)
      ws.boundary_state[i] = std::isfinite((*result.normals)[i].normal_x) ? kBlocker : kNone;
    for (const auto i : ws.refined_kept) ws.boundary_state[i] = kCandidate;
    // The neighbours on the other side of each refined point's new state.
    ws.boundary.clear();
    for (const auto i : *ws.refined) {
      const std::uint8_t other = opposite(ws.boundary_state[i]);
      // After box_reject_passes rounds a rejected point no longer questions its ground.
      if (other == kNone || (other == kCandidate && pass + 1 >= p.box_reject_passes)) continue;
      forSquare(i, [&](pcl::index_t j) {
        if (ws.boundary_state[j] == other) ws.boundary.push_back(j);
        return false;
      });
    }
  }
}

void GreenSegPipeline::findHalo(GreenSegResult& result, bool organized) const {
  auto& ws = *workspace_;
  const auto& p = parameters_;
  // The base ground that Eq. 14 or 16 rejects with a normal of its own (enough neighbours).
  const auto sparse =
      static_cast<std::uint32_t>(organized ? fewestNeededNeighbours(p) : p.n_neighbors);
  const RaisedRule raised = RaisedRule::of(p);
  ws.halo_points->clear();
  for (const auto i : *ws.base_ground) {
    const float kappa = (*result.normals)[i].curvature;
    if (!std::isfinite(kappa) || result.neighbours[i] < sparse) continue;
    const float delta = result.plane.signedDistance((*result.cloud)[i].getVector3fMap());
    if (!(result.rho[i] >= p.rho_min) || !(kappa <= p.kappa_max) ||
        !raised.passes(result.rho[i], delta, kappa))
      ws.halo_points->push_back(i);
  }
  ws.halo.setParameters(p);
  ws.halo.setInputCloud(result.cloud);
  ws.halo.setIndices(ws.halo_points);
  ws.halo.setSurfaceIndices(ws.valid);
  ws.halo.setGroundPlane(result.plane);
  ws.halo.setProjection(organized ? &ws.projection : nullptr);
  ws.halo.compute(ws.halo_rescued);
}

namespace {
constexpr std::uint8_t kPassesRho = 1, kPassesBoth = 2;  // candidate_state's bits
}  // namespace

void GreenSegPipeline::filterCandidates(GreenSegResult& result) const {
  auto& ws = *workspace_;
  const auto& p = parameters_;
  ws.rho_filter.setGroundPlane(result.plane);  // Eq. 14
  ws.rho_filter.setRhoMin(static_cast<float>(p.rho_min));
  ws.rho_filter.setRaisedRule(RaisedRule::of(p));
  ws.kappa_filter.setKappaMax(static_cast<float>(p.kappa_max));  // Eq. 16
  ws.candidate_state.resize(result.cloud->size());
  ws.kappa_candidates->clear();
  result.rho_candidates = decideCandidates(result, *ws.base_ground, *ws.kappa_candidates);
  result.kappa_candidates = ws.kappa_candidates->size();
}

std::size_t GreenSegPipeline::decideCandidates(const GreenSegResult& result,
                                               const pcl::Indices& points,
                                               pcl::Indices& kept) const {
  auto& ws = *workspace_;
  // The filters' own tests, both in one pass: the rho filter's output fed to the kappa
  // filter, without the two passes over the points and their lists.
  std::size_t rho_passed = 0;
  for (const auto i : points) {
    const pcl::Normal& m = (*result.normals)[i];
    const bool rho = NormalConsistencyFilter<Point>::hasSurface(m) &&
                     ws.rho_filter.accepts((*result.cloud)[i], m);
    const bool both = rho && ws.kappa_filter.accepts(m);
    ws.candidate_state[i] =
        static_cast<std::uint8_t>((rho ? kPassesRho : 0) | (both ? kPassesBoth : 0));
    rho_passed += rho ? 1 : 0;
    if (both) kept.push_back(i);
  }
  return rho_passed;
}

void GreenSegPipeline::refineOnFullResolution(GreenSegResult& result, bool decided) const {
  auto& ws = *workspace_;
  const auto& p = parameters_;
  if (!decided) filterCandidates(result);
  // The rejected base ground: a thin lattice sphere rejects the far floor (Eq. 14).
  ws.boundary.clear();
  for (const auto i : *ws.base_ground)
    if (!(ws.candidate_state[i] & kPassesBoth)) ws.boundary.push_back(i);
  ws.refined->clear();
  ws.full_sphere.refine(ws.projection, result.plane.normal, *result.cloud, ws.boundary,
                        *result.normals, result.neighbours, *ws.refined);
  if (p.density_fill > 0.0) applyDensityThreshold(result, *ws.refined);
  for (const auto i : *ws.refined)
    result.rho[i] = normalConsistency((*result.normals)[i], result.plane.normal);  // Eq. 13
  ws.refined_kept.clear();
  decideCandidates(result, *ws.refined, ws.refined_kept);  // Eqs. 14, 16 on these alone
  result.exact_points += ws.refined->size();
}

void GreenSegPipeline::collectCandidates(GreenSegResult& result) const {
  auto& ws = *workspace_;
  ws.kappa_candidates->clear();
  std::size_t rho_passed = 0;
  for (const auto i : *ws.base_ground) {
    const std::uint8_t state = ws.candidate_state[i];
    rho_passed += (state & kPassesRho) ? 1 : 0;
    if (state & kPassesBoth) ws.kappa_candidates->push_back(i);
  }
  result.rho_candidates = rho_passed;
  result.kappa_candidates = ws.kappa_candidates->size();
}

void GreenSegPipeline::fuse(GreenSegResult& result) const {
  auto& ws = *workspace_;
  ws.fuser.setParameters(parameters_);  // Eqs. 20-21, in place
  ws.fuser.setInputCloud(result.cloud);
  ws.fuser.setIndices(ws.valid);
  ws.fuser.setVerifiedGround(ws.region);
  ws.fuser.setInputNormals(result.normals);
  ws.fuser.fuseInPlace(*result.cloud);
  result.obstacle_indices = ws.fuser.getObstacleIndices();
}

template void GreenSegPipeline::compute<pcl::PointXYZ>(const pcl::PointCloud<pcl::PointXYZ>&,
                                                       GreenSegResult&) const;
template void GreenSegPipeline::compute<pcl::PointXYZL>(const pcl::PointCloud<pcl::PointXYZL>&,
                                                        GreenSegResult&) const;
template void GreenSegPipeline::compute<pcl::PointXYZRGB>(const pcl::PointCloud<pcl::PointXYZRGB>&,
                                                          GreenSegResult&) const;
template void GreenSegPipeline::compute<pcl::PointXYZRGBA>(
    const pcl::PointCloud<pcl::PointXYZRGBA>&, GreenSegResult&) const;

}  // namespace pcl_greenseg
