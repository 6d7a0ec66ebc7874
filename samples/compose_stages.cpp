// GreenSeg composed by hand from its PCL stages, the way a PCL user would wire them:
// every stage is a pcl::Filter / pcl::Feature / segmentation class on pcl::PointXYZL.
//
//   greenseg_compose_stages cloud.pcd m00,m01,...,m23
//
// The cloud is in the camera's optical frame; the 12 numbers are the camera -> base_link
// transform [R|t] (Eq. 1).

#include <cstdio>

#include <pcl/common/transforms.h>

#include <pcl_greenseg/features/local_surface_estimation.h>
#include <pcl_greenseg/filters/curvature_filter.h>
#include <pcl_greenseg/filters/normal_consistency_filter.h>
#include <pcl_greenseg/filters/range_filter.h>
#include <pcl_greenseg/io/extrinsics.h>
#include <pcl_greenseg/io/pcd_io.h>
#include <pcl_greenseg/segmentation/ground_plane_fitter.h>
#include <pcl_greenseg/segmentation/label_fuser.h>
#include <pcl_greenseg/segmentation/seeded_region_growing.h>

using Point = pcl::PointXYZL;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s cloud.pcd m00,...,m23\n", argv[0]);
    return 1;
  }
  std::string error;
  pcl_greenseg::PCDCloud file;
  auto cloud = pcl::make_shared<pcl::PointCloud<Point>>();
  pcl_greenseg::Extrinsics camera_to_base;
  if (!pcl_greenseg::loadPCD(argv[1], file, error) ||
      !pcl_greenseg::toXYZL(file.blob, *cloud, error) ||
      !pcl_greenseg::parseTransform(argv[2], camera_to_base, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  const pcl_greenseg::GreenSegParameters p;  // Table 2

  // Eq. 1: into base_link.
  const Eigen::Isometry3f pose = camera_to_base.cast<float>();
  pcl::transformPointCloud(*cloud, *cloud, pose.matrix());

  // Eq. 2 and the distance limits: P_valid.
  pcl_greenseg::RangeFilter<Point> range;
  range.setParameters(p);
  range.setCameraPose(pose);
  range.setInputCloud(cloud);
  auto valid = pcl::make_shared<pcl::Indices>();
  range.filter(*valid);

  // Eqs. 3-8: the plane, P_ground^(0) and the base labels.
  pcl_greenseg::GroundPlaneFitter<Point> fitter;
  fitter.setParameters(p);
  fitter.setInputCloud(cloud);
  fitter.setIndices(valid);
  pcl::PointIndices base_ground;
  pcl::ModelCoefficients plane;
  if (!fitter.segment(base_ground, plane)) {
    std::printf("no ground plane within %.0f degrees: nothing is ground\n", p.max_incline);
    return 0;
  }
  auto labelled = pcl::make_shared<pcl::PointCloud<Point>>();
  fitter.label(*labelled);

  // Eqs. 10-12, 15: local normals and curvature of the base ground, over P_valid.
  auto ground = pcl::make_shared<pcl::Indices>(base_ground.indices);
  pcl_greenseg::LocalSurfaceEstimation<Point> surface;
  surface.setInputCloud(labelled);
  surface.setIndices(ground);
  surface.setSurfaceIndices(valid);
  surface.setRadiusSearch(p.r_neighbors);
  surface.setMinNeighbours(p.n_neighbors);
  // One normal per cloud point (NaN where none was asked for), as the filters take them.
  auto normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
  surface.computeAligned(*normals);

  // Eqs. 13-14 and 16.
  pcl_greenseg::NormalConsistencyFilter<Point> rho_filter;
  rho_filter.setInputCloud(labelled);
  rho_filter.setIndices(ground);
  rho_filter.setInputNormals(normals);
  rho_filter.setGroundPlane(fitter.getPlane());
  rho_filter.setRhoMin(static_cast<float>(p.rho_min));
  auto rho_ok = pcl::make_shared<pcl::Indices>();
  rho_filter.filter(*rho_ok);

  pcl_greenseg::CurvatureFilter<Point> kappa_filter;
  kappa_filter.setInputCloud(labelled);
  kappa_filter.setIndices(rho_ok);
  kappa_filter.setInputNormals(normals);
  kappa_filter.setKappaMax(static_cast<float>(p.kappa_max));
  auto candidates = pcl::make_shared<pcl::Indices>();
  kappa_filter.filter(*candidates);

  // Eqs. 17-19.
  pcl_greenseg::SeededRegionGrowing<Point> growing;
  growing.setParameters(p);
  growing.setInputCloud(labelled);
  growing.setIndices(candidates);
  growing.setInputNormals(normals);
  growing.setGroundPlane(fitter.getPlane());
  std::vector<pcl::PointIndices> clusters;
  growing.extract(clusters);

  // Eqs. 20-21.
  pcl_greenseg::LabelFuser<Point> fuser;
  fuser.setParameters(p);
  fuser.setInputCloud(labelled);
  fuser.setIndices(valid);
  if (!clusters.empty()) fuser.setVerifiedGround(clusters.front());
  fuser.setInputNormals(normals);
  pcl::PointCloud<Point> fused;
  fuser.filter(fused);

  std::printf(
      "valid %zu, base ground %zu, rho >= rho_min %zu, kappa <= kappa_max %zu, "
      "verified ground %zu, obstacle cloud %zu\n",
      valid->size(), ground->size(), rho_ok->size(), candidates->size(),
      clusters.empty() ? std::size_t{0} : clusters.front().indices.size(),
      fuser.getObstacleIndices().size());
  return 0;
}
