#include "pcl_greenseg/greenseg_pipeline.h"

#include <chrono>
#include <limits>
#include <stdexcept>

#include <pcl/point_types.h>

#include "pcl_greenseg/curvature_filter.h"
#include "pcl_greenseg/ground_plane_fitter.h"
#include "pcl_greenseg/impl/greenseg_pipeline.hpp"
#include "pcl_greenseg/label_fuser.h"
#include "pcl_greenseg/local_surface_estimation.h"
#include "pcl_greenseg/normal_consistency_filter.h"
#include "pcl_greenseg/range_filter.h"
#include "pcl_greenseg/seeded_region_growing.h"

namespace pcl_greenseg {

namespace {

using Point = pcl::PointXYZL;
using Clock = std::chrono::steady_clock;

class StageClock {
 public:
  explicit StageClock(GreenSegResult& result) : result_(result), start_(Clock::now()) {}
  void lap(const char* stage) {
    const auto now = Clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - start_).count();
    result_.timings.push_back({stage, ms});
    result_.total_ms += ms;
    start_ = now;
  }

 private:
  GreenSegResult& result_;
  Clock::time_point start_;
};

pcl::Indices indicesWithLabel(const pcl::PointCloud<Point>& cloud, const pcl::Indices& indices,
                              Label label) {
  pcl::Indices selected;
  for (const auto i : indices)
    if (cloud[i].label == toValue(label)) selected.push_back(i);
  return selected;
}

}  // namespace

GreenSegPipeline::GreenSegPipeline(const GreenSegParameters& parameters, Method method)
    : method_(method) {
  setParameters(parameters);
}

void GreenSegPipeline::setParameters(const GreenSegParameters& parameters) {
  const std::string problem = validate(parameters);
  if (!problem.empty()) throw std::invalid_argument(problem);
  parameters_ = parameters;
}

void GreenSegPipeline::run(GreenSegResult& result) const {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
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
  result.kappa_candidates = result.region_points = 0;
  result.label_counts.fill(0);
  result.rho.assign(n, kNaN);
  result.neighbours.assign(n, 0);
  pcl::Normal no_surface;
  no_surface.normal_x = no_surface.normal_y = no_surface.normal_z = no_surface.curvature = kNaN;
  result.normals->assign(n, no_surface);  // computeAligned overwrites it when there is ground
  result.normals->width = cloud->width;
  result.normals->height = cloud->height;
  StageClock clock(result);
  clock.lap("transform");

  // Eq. 2 and the Table 2 distance limits.
  RangeFilter<Point> range_filter;
  range_filter.setParameters(p);
  const std::optional<Eigen::Isometry3f> pose = extrinsics_ ? extrinsics_ : camera_pose_;
  if (pose) {
    range_filter.setCameraPose(*pose);
  } else {
    range_filter.setDistanceReference(DistanceReference::kRange);
  }
  range_filter.setInputCloud(cloud);
  auto valid = pcl::make_shared<pcl::Indices>();
  range_filter.filter(*valid);
  result.valid_points = valid->size();
  clock.lap("range_filter");

  // Eqs. 3-8.
  GroundPlaneFitter<Point> fitter;
  fitter.setParameters(p);
  fitter.setInputCloud(cloud);
  fitter.setIndices(valid);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  result.plane_found = fitter.segment(inliers, coefficients);
  result.plane = fitter.getPlane();
  fitter.applyLabels(*cloud);
  auto base_ground =
      pcl::make_shared<pcl::Indices>(indicesWithLabel(*cloud, *valid, Label::kGround));
  result.base_ground_points = base_ground->size();
  clock.lap("ground_plane");

  if (method_ == Method::kGreenSeg && !base_ground->empty()) {
    // Eqs. 10-12, 15 over the base ground, neighbourhoods from P_valid.
    LocalSurfaceEstimation<Point> surface;
    surface.setInputCloud(cloud);
    surface.setIndices(base_ground);
    surface.setSurfaceIndices(valid);
    surface.setRadiusSearch(p.r_neighbors);
    surface.setMinNeighbours(p.n_neighbors);
    surface.computeAligned(*result.normals, &result.neighbours);
    for (const auto i : *base_ground)
      result.rho[i] = normalConsistency((*result.normals)[i], result.plane.normal);  // Eq. 13
    clock.lap("local_surface");

    NormalConsistencyFilter<Point> rho_filter;  // Eq. 14
    rho_filter.setInputCloud(cloud);
    rho_filter.setIndices(base_ground);
    rho_filter.setInputNormals(result.normals);
    rho_filter.setGroundPlane(result.plane);
    rho_filter.setRhoMin(static_cast<float>(p.rho_min));
    auto rho_candidates = pcl::make_shared<pcl::Indices>();
    rho_filter.filter(*rho_candidates);
    result.rho_candidates = rho_candidates->size();

    CurvatureFilter<Point> kappa_filter;  // Eq. 16
    kappa_filter.setInputCloud(cloud);
    kappa_filter.setIndices(rho_candidates);
    kappa_filter.setInputNormals(result.normals);
    kappa_filter.setKappaMax(static_cast<float>(p.kappa_max));
    auto kappa_candidates = pcl::make_shared<pcl::Indices>();
    kappa_filter.filter(*kappa_candidates);
    result.kappa_candidates = kappa_candidates->size();
    clock.lap("filters");

    SeededRegionGrowing<Point> growing;  // Eqs. 17-19
    growing.setParameters(p);
    growing.setInputCloud(cloud);
    growing.setIndices(kappa_candidates);
    growing.setInputNormals(result.normals);
    growing.setGroundPlane(result.plane);
    pcl::PointIndices region;
    growing.segment(region);
    result.seed = growing.getSeedIndex();
    result.region_points = region.indices.size();
    clock.lap("region_growing");

    LabelFuser<Point> fuser;  // Eqs. 20-21
    fuser.setParameters(p);
    fuser.setInputCloud(cloud);
    fuser.setIndices(valid);
    fuser.setVerifiedGround(region);
    fuser.setInputNormals(result.normals);
    fuser.filter(*cloud);
    result.obstacle_indices = fuser.getObstacleIndices();
    clock.lap("fusion");
  } else {
    result.obstacle_indices = indicesWithLabel(*cloud, *valid, Label::kObstacle);  // Eq. 9
  }
  for (const auto& point : *cloud) ++result.label_counts[toValue(labelFromValue(point.label))];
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
