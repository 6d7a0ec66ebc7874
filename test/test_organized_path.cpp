// The organized fast path against the kd-tree reference on ray-cast depth images: a floor
// seen from 1 m at 45 degrees, a box on it, a 2 cm and a 10 cm strip without returns.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include <pcl/common/transforms.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/features/local_surface_estimation.h"
#include "pcl_greenseg/features/organized_local_surface_estimation.h"
#include "pcl_greenseg/features/organized_projection.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"
#include "pcl_greenseg/segmentation/organized_seeded_region_growing.h"
#include "pcl_greenseg/segmentation/seeded_region_growing.h"
#include "ray_cast_scene.h"

namespace pcl_greenseg::test {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZL>;

constexpr int kWidth = 320, kHeight = 240;
constexpr float kF = 280.0F, kCx = 159.5F, kCy = 119.5F;

struct DepthScene {
  Cloud camera;  ///< organized, optical frame
  Eigen::Isometry3f mount = fromXyzRpy(0.0, 0.0, 1.0, 0.0, 45.0, 0.0).cast<float>();
};

/// The floor z = 0 with two strips without returns (2 cm and 10 cm wide) and the box
/// [1.0, 1.2] x [-0.1, 0.1] x [0, 0.3].
DepthScene renderScene(float noise_m) {
  DepthScene scene;
  const std::vector<Box> boxes = {{{1.0F, -0.1F, 0.0F}, {1.2F, 0.1F, 0.3F}}};
  const FloorReturns strips = [](float x, float) {
    return !((x > 1.60F && x < 1.62F) || (x > 1.90F && x < 2.00F));
  };
  scene.camera =
      renderDepth(PinholeImage{kWidth, kHeight, kF, kCx, kCy}, scene.mount, boxes, strips, noise_m);
  return scene;
}

GreenSegResult runPipeline(const DepthScene& scene, SearchMethod search, double max_step = 0.0) {
  GreenSegParameters parameters;
  parameters.search = search;
  parameters.max_step = max_step;
  GreenSegPipeline pipeline(parameters);
  pipeline.setExtrinsics(scene.mount);
  GreenSegResult result;
  pipeline.compute(scene.camera, result);
  return result;
}

TEST(OrganizedProjection, FitRecoversThePinholeOfADepthImage) {
  const DepthScene scene = renderScene(0.0F);
  pcl::Indices valid;
  for (std::size_t i = 0; i < scene.camera.size(); ++i)
    if (std::isfinite(scene.camera[i].z)) valid.push_back(static_cast<pcl::index_t>(i));
  OrganizedProjection projection;
  std::string why;
  ASSERT_TRUE(projection.fit(scene.camera, valid, Eigen::Isometry3f::Identity(), &why)) << why;
  EXPECT_NEAR(projection.fx(), kF, 1e-3);
  EXPECT_NEAR(projection.fy(), kF, 1e-3);
  EXPECT_NEAR(projection.cx(), kCx, 1e-3);
  EXPECT_NEAR(projection.cy(), kCy, 1e-3);
  EXPECT_LT(projection.residual(), 1e-3);

  // The same cloud in base_link with its mount: the same model.
  Cloud base;
  pcl::transformPointCloud(scene.camera, base, scene.mount.matrix());
  ASSERT_TRUE(projection.fit(base, valid, scene.mount, &why)) << why;
  EXPECT_NEAR(projection.fx(), kF, 1e-2);

  // Not organized, or not a pinhole image: refused with a reason.
  Cloud flat = scene.camera;
  flat.width = static_cast<std::uint32_t>(flat.size());
  flat.height = 1;
  EXPECT_FALSE(projection.fit(flat, valid, Eigen::Isometry3f::Identity(), &why));
  EXPECT_EQ(why, "the cloud is not organized");
  Cloud shuffled = scene.camera;
  std::swap(shuffled[valid[10]], shuffled[valid[valid.size() / 2]]);
  EXPECT_FALSE(projection.fit(shuffled, valid, Eigen::Isometry3f::Identity(), &why));
  EXPECT_EQ(why, "the points do not follow one pinhole projection");
}

TEST(OrganizedProjection, WindowHoldsEveryPointOfTheSphere) {
  const DepthScene scene = renderScene(0.002F);
  pcl::Indices valid;
  for (std::size_t i = 0; i < scene.camera.size(); ++i)
    if (std::isfinite(scene.camera[i].z)) valid.push_back(static_cast<pcl::index_t>(i));
  OrganizedProjection projection;
  ASSERT_TRUE(projection.fit(scene.camera, valid, Eigen::Isometry3f::Identity()));
  const float r = 0.05F;
  std::size_t checked = 0;
  for (std::size_t k = 0; k < valid.size(); k += 97) {
    const pcl::index_t i = valid[k];
    const Eigen::Vector3f p = scene.camera[i].getVector3fMap();
    int half_u = 0, half_v = 0;
    ASSERT_TRUE(projection.window(p, r, half_u, half_v));
    for (const auto j : valid) {
      if ((scene.camera[j].getVector3fMap() - p).norm() > r) continue;
      EXPECT_LE(std::abs(j % kWidth - i % kWidth), half_u);
      EXPECT_LE(std::abs(j / kWidth - i / kWidth), half_v);
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000U);
}

/// The kd-tree reference on a scene, and an organized estimator set up on its base ground.
struct SurfaceCase {
  GreenSegResult reference;
  pcl::shared_ptr<pcl::Indices> base_ground = pcl::make_shared<pcl::Indices>();
  pcl::shared_ptr<pcl::Indices> valid = pcl::make_shared<pcl::Indices>();
  OrganizedProjection projection;
  bool fitted = false;

  explicit SurfaceCase(const DepthScene& scene)
      : reference(runPipeline(scene, SearchMethod::kKdTree)) {
    for (std::size_t i = 0; i < reference.cloud->size(); ++i) {
      if (reference.neighbours[i] > 0) base_ground->push_back(static_cast<pcl::index_t>(i));
      if ((*reference.cloud)[i].label != 0) valid->push_back(static_cast<pcl::index_t>(i));
    }
    fitted = projection.fit(*reference.cloud, *valid, scene.mount);
  }
  void configure(OrganizedLocalSurfaceEstimation<pcl::PointXYZL>& organized) const {
    organized.setInputCloud(reference.cloud);
    organized.setIndices(base_ground);
    organized.setSurfaceIndices(valid);
    organized.setProjection(projection);
    organized.setGroundPlane(reference.plane);
    organized.setRadiusSearch(0.05);
  }
};

TEST(OrganizedLocalSurfaceEstimation, ExactPassFindsTheKdTreeSphere) {
  const SurfaceCase test_case(renderScene(0.002F));
  const GreenSegResult& reference = test_case.reference;
  const auto& base_ground = test_case.base_ground;
  ASSERT_GT(base_ground->size(), 5000U);
  ASSERT_TRUE(test_case.fitted);

  OrganizedLocalSurfaceEstimation<pcl::PointXYZL> organized;
  test_case.configure(organized);
  organized.setExactOnly(true);
  pcl::PointCloud<pcl::Normal> normals;
  std::vector<std::uint32_t> counts;
  organized.computeAligned(normals, &counts);
  EXPECT_EQ(organized.getExactCount(), base_ground->size());
  EXPECT_EQ(normals.width, static_cast<std::uint32_t>(kWidth));
  EXPECT_EQ(normals.height, static_cast<std::uint32_t>(kHeight));
  for (const auto i : *base_ground) {
    ASSERT_EQ(counts[i], reference.neighbours[i]) << "pixel " << i;
    const pcl::Normal& a = normals[i];
    const pcl::Normal& b = (*reference.normals)[i];
    ASSERT_EQ(std::isfinite(a.normal_x), std::isfinite(b.normal_x)) << "pixel " << i;
    if (!std::isfinite(a.normal_x)) continue;
    EXPECT_NEAR(a.normal_x, b.normal_x, 1e-4);
    EXPECT_NEAR(a.normal_z, b.normal_z, 1e-4);
    EXPECT_NEAR(a.curvature, b.curvature, 1e-5 + 1e-3 * b.curvature);
  }
}

TEST(OrganizedLocalSurfaceEstimation, ThreadsGiveTheSameNormalsBitForBit) {
  const SurfaceCase test_case(renderScene(0.003F));
  ASSERT_GT(test_case.base_ground->size(), 3U * 4096U);  // enough points for three threads
  ASSERT_TRUE(test_case.fitted);
  const auto estimate = [&](unsigned int threads, pcl::PointCloud<pcl::Normal>& normals,
                            std::vector<std::uint32_t>& counts) {
    OrganizedLocalSurfaceEstimation<pcl::PointXYZL> organized;
    test_case.configure(organized);
    organized.setNumberOfThreads(threads);
    organized.computeAligned(normals, &counts);
    return organized.getExactCount();
  };
  pcl::PointCloud<pcl::Normal> one, many;
  std::vector<std::uint32_t> one_counts, many_counts;
  const std::size_t exact = estimate(1, one, one_counts);
  EXPECT_GT(exact, 0U);  // the box's foot and the strips' edges reach the exact pass
  for (const unsigned int threads : {2U, 3U}) {
    EXPECT_EQ(estimate(threads, many, many_counts), exact) << threads;
    ASSERT_EQ(many.size(), one.size());
    EXPECT_EQ(many_counts, one_counts) << threads;
    EXPECT_EQ(std::memcmp(many.data(), one.data(), one.size() * sizeof(pcl::Normal)), 0)
        << threads << " threads";
  }
}

class OrganizedPipeline : public ::testing::TestWithParam<float> {};

TEST_P(OrganizedPipeline, LabelsAreTheReferenceLabels) {
  const DepthScene scene = renderScene(GetParam());
  const GreenSegResult reference = runPipeline(scene, SearchMethod::kKdTree);
  const GreenSegResult organized = runPipeline(scene, SearchMethod::kAuto);
  EXPECT_EQ(reference.search, "kdtree");
  ASSERT_EQ(organized.search, "organized") << organized.search_note;
  EXPECT_EQ(organized.cloud->width, static_cast<std::uint32_t>(kWidth));
  EXPECT_EQ(organized.cloud->height, static_cast<std::uint32_t>(kHeight));
  ASSERT_EQ(organized.cloud->size(), reference.cloud->size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < reference.cloud->size(); ++i)
    differ += (*reference.cloud)[i].label != (*organized.cloud)[i].label ? 1 : 0;
  EXPECT_EQ(differ, 0U);
  EXPECT_EQ(organized.region_points, reference.region_points);
  EXPECT_EQ(organized.seed, reference.seed);
  // The scene has what the exact pass is for: the box's foot, the strips' edges.
  EXPECT_GT(organized.exact_points, 0U);
  EXPECT_LT(organized.exact_points, organized.base_ground_points);
}

INSTANTIATE_TEST_SUITE_P(Noise, OrganizedPipeline, ::testing::Values(0.0F, 0.003F));

/// The floor and a low flat box [0.8, 1.0] x [-0.1, 0.1] x [0, kLowTop] in front of the robot:
/// the floor at the foot of its near wall and the top near its rim pass rho and kappa and lie
/// within r_g of each other, so without a step limit the top is "ground".
constexpr float kLowTop = 0.03F;
DepthScene renderLowTopScene(float noise_m) {
  DepthScene scene;
  const std::vector<Box> boxes = {{{0.8F, -0.1F, 0.0F}, {1.0F, 0.1F, kLowTop}}};
  scene.camera =
      renderDepth(PinholeImage{kWidth, kHeight, kF, kCx, kCy}, scene.mount, boxes, {}, noise_m);
  return scene;
}

/// Ground points on the box top.
std::size_t groundOnLowTop(const GreenSegResult& result) {
  std::size_t count = 0;
  for (const auto& p : *result.cloud)
    if (p.label == toValue(Label::kGround) && p.x > 0.801F && p.x < 0.999F &&
        std::abs(p.y) < 0.099F && p.z > kLowTop / 2)
      ++count;
  return count;
}

class OrganizedStepLimit : public ::testing::TestWithParam<float> {};

TEST_P(OrganizedStepLimit, LabelsAreTheReferenceLabelsWithAStepLimit) {
  const DepthScene scene = renderLowTopScene(GetParam());
  const GreenSegResult joined = runPipeline(scene, SearchMethod::kAuto);
  const std::size_t top = groundOnLowTop(joined);
  EXPECT_GT(top, 500U);  // the paper's reading: the 3 cm top is ground
  const GreenSegResult reference = runPipeline(scene, SearchMethod::kKdTree, 0.02);
  const GreenSegResult organized = runPipeline(scene, SearchMethod::kAuto, 0.02);
  ASSERT_EQ(organized.search, "organized") << organized.search_note;
  ASSERT_EQ(organized.cloud->size(), reference.cloud->size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < reference.cloud->size(); ++i)
    differ += (*reference.cloud)[i].label != (*organized.cloud)[i].label ? 1 : 0;
  EXPECT_EQ(differ, 0U);
  EXPECT_EQ(organized.region_points, reference.region_points);
  EXPECT_EQ(organized.seed, reference.seed);
  // The limit takes the top out of the region and nothing else: the floor stays whole.
  EXPECT_EQ(groundOnLowTop(organized), 0U);
  EXPECT_EQ(organized.region_points, joined.region_points - top);
}

INSTANTIATE_TEST_SUITE_P(Noise, OrganizedStepLimit, ::testing::Values(0.0F, 0.003F));

TEST(OrganizedSeededRegionGrowing, BridgesGapsNarrowerThanRgOnly) {
  const DepthScene scene = renderScene(0.0F);
  const GreenSegResult result = runPipeline(scene, SearchMethod::kOrganized);
  const Cloud& out = *result.cloud;
  std::size_t beyond_narrow = 0, beyond_wide = 0;
  for (const auto& point : out) {
    if (point.label != toValue(Label::kGround)) continue;
    if (point.x > 1.62F && point.x < 1.90F) ++beyond_narrow;
    if (point.x > 2.00F) ++beyond_wide;
  }
  EXPECT_GT(beyond_narrow, 300U);  // 2 cm < r_g: the region crosses
  EXPECT_EQ(beyond_wide, 0U);      // 10 cm > r_g: it stops
  std::size_t far_floor = 0;
  for (const auto& point : out)
    if (point.x > 2.05F && point.label == toValue(Label::kObstacle)) ++far_floor;
  EXPECT_GT(far_floor, 300U);  // rejected ground beyond the cut (Eq. 21)
}

TEST(OrganizedPipeline, OrganizedSearchNeedsAPixelGrid) {
  DepthScene scene = renderScene(0.0F);
  scene.camera.width = static_cast<std::uint32_t>(scene.camera.size());
  scene.camera.height = 1;
  EXPECT_THROW(runPipeline(scene, SearchMethod::kOrganized), std::runtime_error);
  const GreenSegResult fallback = runPipeline(scene, SearchMethod::kAuto);
  EXPECT_EQ(fallback.search, "voxel");
  EXPECT_EQ(fallback.search_note, "the cloud is not organized");
}

TEST(OrganizedProjection, EstimatesTheCameraPoseOfACloudInBaseLink) {
  const DepthScene scene = renderScene(0.002F);
  Cloud base;
  pcl::transformPointCloud(scene.camera, base, scene.mount);
  pcl::Indices valid;
  for (std::size_t i = 0; i < base.size(); ++i)
    if (std::isfinite(base[i].z)) valid.push_back(static_cast<pcl::index_t>(i));
  Eigen::Isometry3f pose;
  ASSERT_TRUE(OrganizedProjection::estimateCameraPose(base, valid, pose));
  EXPECT_LT((pose.translation() - scene.mount.translation()).norm(), 0.01F);
  const Eigen::AngleAxisf error(pose.linear().transpose() * scene.mount.linear());
  EXPECT_LT(error.angle(), 0.5F * 3.14159265F / 180.0F);
  OrganizedProjection projection;
  ASSERT_TRUE(projection.fit(base, valid, pose));
  EXPECT_NEAR(projection.fx(), kF, 1.0F);
  EXPECT_NEAR(projection.cx(), kCx, 1.0F);
  // A mirrored grid (columns reversed) is no camera image: whatever pose the DLT returns,
  // no pinhole fits it.
  Cloud mirrored = base;
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) mirrored.at(u, v) = base.at(kWidth - 1 - u, v);
  pcl::Indices mirrored_valid;
  for (std::size_t i = 0; i < mirrored.size(); ++i)
    if (std::isfinite(mirrored[i].z)) mirrored_valid.push_back(static_cast<pcl::index_t>(i));
  Eigen::Isometry3f mirrored_pose = Eigen::Isometry3f::Identity();
  OrganizedProjection::estimateCameraPose(mirrored, mirrored_valid, mirrored_pose);
  EXPECT_FALSE(OrganizedProjection().fit(mirrored, mirrored_valid, mirrored_pose));
}

TEST(OrganizedPipeline, ACloudInBaseLinkTakesTheOrganizedPath) {
  // Without extrinsics or a camera pose, from its VIEWPOINT or from its pixel grid: the
  // organized path, with the kd-tree reference's labels.
  const DepthScene scene = renderScene(0.002F);
  Cloud base;
  pcl::transformPointCloud(scene.camera, base, scene.mount);
  Cloud with_viewpoint = base;
  with_viewpoint.sensor_origin_.head<3>() = scene.mount.translation();
  with_viewpoint.sensor_orientation_ = Eigen::Quaternionf(scene.mount.linear());
  for (const Cloud* cloud : {&base, &with_viewpoint}) {
    GreenSegResult organized, reference;
    GreenSegParameters parameters;
    GreenSegPipeline(parameters).compute(*cloud, organized);
    ASSERT_EQ(organized.search, "organized") << organized.search_note;
    parameters.search = SearchMethod::kKdTree;
    GreenSegPipeline(parameters).compute(*cloud, reference);
    ASSERT_GT(organized.region_points, 10000U);
    for (std::size_t i = 0; i < reference.cloud->size(); ++i)
      ASSERT_EQ((*organized.cloud)[i].label, (*reference.cloud)[i].label) << i;
  }
}

TEST(OrganizedPipeline, OnePipelineGivesTheSameLabelsFrameAfterFrame) {
  const DepthScene scene = renderScene(0.003F);
  GreenSegPipeline pipeline;
  pipeline.setExtrinsics(scene.mount);
  GreenSegResult first, again;
  pipeline.compute(scene.camera, first);
  pipeline.compute(renderScene(0.0F).camera, again);  // another frame in between
  pipeline.compute(scene.camera, again);
  ASSERT_EQ(first.cloud->size(), again.cloud->size());
  for (std::size_t i = 0; i < first.cloud->size(); ++i)
    ASSERT_EQ((*first.cloud)[i].label, (*again.cloud)[i].label) << i;
  EXPECT_EQ(first.exact_points, again.exact_points);
}

}  // namespace
}  // namespace pcl_greenseg::test
