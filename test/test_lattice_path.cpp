// The lattice path (-search lattice, issue 18) on ray-cast depth images: its contract is
// agreement with the exact organized path, measured here on built scenes and in
// docs/lattice.md on every real frame.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include <pcl/common/transforms.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/features/lattice_local_surface_estimation.h"
#include "pcl_greenseg/features/organized_projection.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"
#include "pcl_greenseg/segmentation/ground_plane_fitter.h"
#include "ray_cast_scene.h"
#include "two_box_scene.h"

namespace pcl_greenseg::test {
namespace {

using namespace two_box;  // NOLINT(google-build-using-namespace): the shared scene

TEST(LatticeLocalSurfaceEstimation, AFloorGetsItsNormalAndTheDisksCount) {
  // A bare floor without noise: every window is one clean plane, the normal is the floor's
  // and |N_i| the points of the disk of radius r (compared with the exact organized count).
  const Cloud camera = renderFloor();
  auto cloud = pcl::make_shared<Cloud>();
  pcl::transformPointCloud(camera, *cloud, kMount);
  auto valid = pcl::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < cloud->size(); ++i)
    if (std::isfinite((*cloud)[i].z)) valid->push_back(static_cast<pcl::index_t>(i));
  ASSERT_GT(valid->size(), 50000U);
  OrganizedProjection projection;
  ASSERT_TRUE(projection.fit(*cloud, *valid, kMount));
  LatticeLocalSurfaceEstimation<pcl::PointXYZL> lattice;
  lattice.setInputCloud(cloud);
  lattice.setIndices(valid);
  lattice.setSurfaceIndices(valid);
  lattice.setRadiusSearch(0.05);
  lattice.setProjection(projection);
  lattice.setGroundPlane(GroundPlane());
  pcl::PointCloud<pcl::Normal> normals;
  std::vector<std::uint32_t> counts;
  lattice.computeAligned(normals, &counts);
  ASSERT_EQ(normals.size(), cloud->size());
  EXPECT_EQ(normals.width, cloud->width);
  EXPECT_EQ(normals.height, cloud->height);
  std::size_t checked = 0, close = 0;
  for (const auto i : *valid) {
    const pcl::PointXYZL& p = (*cloud)[i];
    const float ground_range = std::hypot(p.x, p.y);
    if (ground_range < 0.6F || ground_range > 2.5F) continue;  // inside the image, not grazing
    ASSERT_TRUE(std::isfinite(normals[i].normal_z)) << i;
    EXPECT_GT(normals[i].normal_z, 0.9999F) << i;
    EXPECT_LT(normals[i].curvature, 1e-4F) << i;
    // The disk's points: the floor's density at p times pi r^2.
    const Eigen::Vector3f c = kMount.inverse() * p.getVector3fMap();
    const float pixel = c.z() / kF;  // metres per pixel across the ray
    const float cos_incidence = std::abs(c.normalized().dot(kMount.linear().transpose().col(2)));
    const float density = cos_incidence / (pixel * pixel);
    const float disk = 3.14159265F * 0.05F * 0.05F * density;
    // Far away the sphere is sampled, its count a multiple of the sampling step's area.
    EXPECT_NEAR(static_cast<float>(counts[i]), disk, 0.5F * disk) << i;
    close += std::abs(static_cast<float>(counts[i]) - disk) <= 0.2F * disk ? 1 : 0;
    ++checked;
  }
  EXPECT_GT(checked, 20000U);
  EXPECT_GT(close, checked * 95 / 100);
  // Only the far, grazing part of a bare floor needs a sampled sphere.
  EXPECT_LT(lattice.getSampledCount(), valid->size() / 10);
}

TEST(LatticePipeline, AgreesWithTheExactOrganizedPath) {
  expectAgreementWithExact(SearchMethod::kLattice, 0.99);
}

TEST(LatticePipeline, BoxWallsBelowTheBandAreObstacleAndNoBoxTopIsGround) {
  // The lower 12 cm of the walls are base ground by Eq. 6: only the sampled spheres (the
  // cell windows there are not one plane) give them the wall's normal, rejected to obstacle.
  // The low box's top (8 cm) is a flat candidate joined to nothing: its rim's spheres reach
  // the walls.
  const Cloud camera = renderBoxes(0.0F);
  const GreenSegResult lattice = runPipeline(camera, SearchMethod::kLattice);
  std::size_t walls = 0;
  for (const pcl::PointXYZL& p : *lattice.cloud) {
    if (labelFromValue(p.label) == Label::kUnknown) continue;
    const bool tall = onTallBox(p), low = onLowBox(p);
    if (!tall && !low) continue;
    EXPECT_NE(labelFromValue(p.label), Label::kGround) << p.x << ' ' << p.y << ' ' << p.z;
    if (tall && p.z < 0.1F) {
      ++walls;
      EXPECT_EQ(labelFromValue(p.label), Label::kObstacle) << p.x << ' ' << p.y << ' ' << p.z;
    }
  }
  EXPECT_GT(walls, 200U);
  EXPECT_GT(lattice.exact_points, 0U);  // spheres were sampled
}

TEST(LatticePipeline, SameLabelsRunAfterRunAndFrameAfterFrame) {
  const Cloud camera = renderBoxes(0.002F);
  GreenSegParameters parameters;
  parameters.search = SearchMethod::kLattice;
  GreenSegPipeline pipeline(parameters);
  pipeline.setExtrinsics(kMount);
  GreenSegResult first, second;
  pipeline.compute(camera, first);
  pipeline.compute(camera, second);
  const GreenSegResult fresh = runPipeline(camera, SearchMethod::kLattice);
  for (std::size_t i = 0; i < first.cloud->size(); ++i) {
    ASSERT_EQ((*first.cloud)[i].label, (*second.cloud)[i].label) << i;
    ASSERT_EQ((*first.cloud)[i].label, (*fresh.cloud)[i].label) << i;
  }
  EXPECT_EQ(first.rho.size(), second.rho.size());
  EXPECT_EQ(0, std::memcmp(first.rho.data(), second.rho.data(), first.rho.size() * sizeof(float)));
}

TEST(LatticePipeline, NeedsAPixelGrid) {
  Cloud camera = renderBoxes(0.0F);
  camera.width = static_cast<std::uint32_t>(camera.size());
  camera.height = 1;
  GreenSegParameters parameters;
  parameters.search = SearchMethod::kLattice;
  GreenSegPipeline pipeline(parameters);
  pipeline.setExtrinsics(kMount);
  GreenSegResult result;
  EXPECT_THROW(pipeline.compute(camera, result), std::runtime_error);
}

TEST(GroundPlaneFitter, RefinedOnTheSampleThenOnceOnAllIsTheFullRefinement) {
  // A noisy floor with clutter: Eq. 7 to its fixed point on all points, and on the
  // subsample then once on all points, give the same plane to well under a millimetre.
  const Cloud camera = renderBoxes(0.003F);
  auto cloud = pcl::make_shared<Cloud>();
  pcl::transformPointCloud(camera, *cloud, kMount);
  auto valid = pcl::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < cloud->size(); ++i)
    if (std::isfinite((*cloud)[i].z)) valid->push_back(static_cast<pcl::index_t>(i));
  GreenSegParameters parameters;
  parameters.plane_max_samples = 5000;
  GroundPlane planes[2];
  for (int on_sample = 0; on_sample < 2; ++on_sample) {
    GroundPlaneFitter<pcl::PointXYZL> fitter;
    fitter.setParameters(parameters);
    fitter.setRefineOnSample(on_sample == 1);
    fitter.setInputCloud(cloud);
    fitter.setIndices(valid);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coefficients;
    ASSERT_TRUE(fitter.segment(inliers, coefficients));
    planes[on_sample] = fitter.getPlane();
  }
  EXPECT_LT((planes[0].normal - planes[1].normal).norm(), 1e-4F);
  EXPECT_NEAR(planes[0].d, planes[1].d, 1e-4F);
}

TEST(SearchMethodNames, LatticeRoundTrips) {
  SearchMethod method = SearchMethod::kAuto;
  ASSERT_TRUE(fromString("lattice", method));
  EXPECT_EQ(method, SearchMethod::kLattice);
  EXPECT_EQ(toString(SearchMethod::kLattice), "lattice");
}

}  // namespace
}  // namespace pcl_greenseg::test
