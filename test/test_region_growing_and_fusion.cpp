#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/features/organized_projection.h"
#include "pcl_greenseg/segmentation/label_fuser.h"
#include "pcl_greenseg/segmentation/organized_seeded_region_growing.h"
#include "pcl_greenseg/segmentation/seeded_region_growing.h"
#include "synthetic_scenes.h"

namespace pcl_greenseg::test {
namespace {

constexpr float kStep = 0.012F;

pcl::shared_ptr<pcl::PointCloud<pcl::Normal>> verticalNormals(std::size_t n) {
  pcl::Normal up;
  up.normal_x = up.normal_y = 0.0F;
  up.normal_z = 1.0F;
  up.curvature = 0.0F;
  auto normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
  normals->assign(n, up);
  return normals;
}

pcl::Indices range(std::size_t begin, std::size_t end) {
  pcl::Indices indices;
  for (std::size_t i = begin; i < end; ++i) indices.push_back(static_cast<int>(i));
  return indices;
}

// A small fragment right in front of the robot, then a gap, then the real floor.
struct FragmentScene {
  pcl::shared_ptr<Cloud> cloud = pcl::make_shared<Cloud>();
  std::size_t fragment_end = 0, floor_end = 0;
  FragmentScene() {
    addFloor(*cloud, 0.30F, 0.36F, -0.03F, 0.03F, kStep);  // 6 x 6 cm fragment
    fragment_end = cloud->size();
    addFloor(*cloud, 0.50F, 1.50F, -0.50F, 0.50F, kStep);  // floor from 14 cm further
    floor_end = cloud->size();
    finishUnorganized(*cloud);
  }
};

TEST(SeededRegionGrowing, ClosestRuleIsEq17) {
  FragmentScene scene;
  SeededRegionGrowing<pcl::PointXYZL> growing;
  growing.setInputCloud(scene.cloud);
  growing.setInputNormals(verticalNormals(scene.cloud->size()));
  growing.setSeedRule(SeedRule::kClosest);
  pcl::PointIndices region;
  growing.segment(region);
  EXPECT_EQ(region.indices, range(0, scene.fragment_end));
  // The seed is the fragment point nearest the robot in xy: x = 0.30, y = 0.
  const auto& seed = (*scene.cloud)[growing.getSeedIndex()];
  EXPECT_FLOAT_EQ(seed.x, 0.30F);
  EXPECT_LE(std::abs(seed.y), 0.0061F);  // the grid has no y = 0 column
}

TEST(SeededRegionGrowing, BandRulePrefersTheComponentThatFillsTheNearBand) {
  FragmentScene scene;
  SeededRegionGrowing<pcl::PointXYZL> growing;
  growing.setInputCloud(scene.cloud);
  growing.setInputNormals(verticalNormals(scene.cloud->size()));
  growing.setSeedRule(SeedRule::kBand, 0.5F);
  pcl::PointIndices region;
  growing.segment(region);
  EXPECT_EQ(region.indices, range(scene.fragment_end, scene.floor_end));
  std::vector<pcl::PointIndices> clusters;
  growing.extract(clusters);
  ASSERT_EQ(clusters.size(), 1U);
  EXPECT_EQ(clusters[0].indices, region.indices);
}

TEST(SeededRegionGrowing, Eq18ConditionsExcludePoints) {
  FragmentScene scene;
  auto normals = verticalNormals(scene.cloud->size());
  // Break the floor in two: a column of points with tilted normals (rho < rho_min) at x=1.
  std::size_t broken = 0;
  for (std::size_t i = scene.fragment_end; i < scene.floor_end; ++i)
    if (std::abs((*scene.cloud)[i].x - 1.004F) < 0.03F) {
      (*normals)[i].normal_x = 1.0F;
      (*normals)[i].normal_z = 0.0F;
      ++broken;
    }
  ASSERT_GT(broken, 0U);
  // And lift one far point 20 cm: |delta| > h_ground.
  (*scene.cloud)[scene.floor_end - 1].z = 0.2F;
  SeededRegionGrowing<pcl::PointXYZL> growing;
  growing.setInputCloud(scene.cloud);
  growing.setIndices(pcl::make_shared<pcl::Indices>(range(scene.fragment_end, scene.floor_end)));
  growing.setInputNormals(normals);
  growing.setSeedRule(SeedRule::kClosest);
  pcl::PointIndices region;
  growing.segment(region);
  ASSERT_FALSE(region.indices.empty());
  for (const auto i : region.indices) {
    ASSERT_LT((*scene.cloud)[i].x, 1.004F - 0.03F);  // growth stops at the broken column
    ASSERT_NE(static_cast<std::size_t>(i), scene.floor_end - 1);
  }
}

// What joins a low flat top to the floor on the real mOSD frames (learn33, learn20): no
// chain of small steps, but a few near-vertical links of 4.3-5.0 cm from the floor at the
// foot of the near wall to the top's rounded rim (rho and kappa pass there, the wall's own
// points do not), within r_g = 5 cm. Here: a camera 1 m above the floor z = 0 looking
// straight down (f = 100 px, 1 cm pixels on the floor), a top at z = 6 cm (u 51-64, v 12-27)
// whose near column u = 50 is the rim at 4.5 cm, no wall points. Every point is a candidate
// (vertical normals). Floor-rim links: step 4.5 cm, 4.5-4.9 cm long; rim-top: 1.5 cm;
// floor-top: never (6 cm > r_g).
struct LowTopScene {
  static constexpr int kWidth = 80, kHeight = 40;
  static constexpr float kF = 100.0F, kCx = 39.25F, kCy = 19.25F;
  pcl::shared_ptr<Cloud> cloud = pcl::make_shared<Cloud>();
  Eigen::Isometry3f mount = Eigen::Isometry3f::Identity();  ///< camera -> base_link
  pcl::Indices floor, top;                                  ///< top holds the rim
  LowTopScene() {
    mount.linear() = Eigen::Vector3f(1.0F, -1.0F, -1.0F).asDiagonal();
    mount.translation() = Eigen::Vector3f(0.8F, 0.0F, 1.0F);
    for (int v = 0; v < kHeight; ++v)
      for (int u = 0; u < kWidth; ++u) {
        const bool on_top = u >= 50 && u <= 64 && v >= 12 && v <= 27;
        const float h = !on_top ? 0.0F : (u == 50 ? 0.045F : 0.06F);
        const float depth = 1.0F - h;
        const Eigen::Vector3f camera((u - kCx) / kF * depth, (v - kCy) / kF * depth, depth);
        const Eigen::Vector3f p = mount * camera;
        (on_top ? top : floor).push_back(static_cast<pcl::index_t>(cloud->size()));
        cloud->push_back(point(p.x(), p.y(), p.z()));
      }
    cloud->width = kWidth;  // push_back left it unorganized
    cloud->height = kHeight;
  }
};

/// Both growers on LowTopScene with `max_step` (Table 2 otherwise); the kd-tree region in
/// `kdtree`, the organized one in `organized`.
void growLowTop(const LowTopScene& scene, double max_step, SeedRule rule, pcl::Indices& kdtree,
                pcl::Indices& organized) {
  GreenSegParameters parameters;
  parameters.max_step = max_step;
  parameters.seed_rule = rule;
  GroundPlane plane;
  plane.normal = Eigen::Vector3f::UnitZ();
  plane.d = 0.0F;
  const auto normals = verticalNormals(scene.cloud->size());
  pcl::PointIndices region;

  SeededRegionGrowing<pcl::PointXYZL> reference;
  reference.setParameters(parameters);
  reference.setInputCloud(scene.cloud);
  reference.setInputNormals(normals);
  reference.setGroundPlane(plane);
  reference.segment(region);
  kdtree = region.indices;

  OrganizedProjection projection;
  projection.set(LowTopScene::kF, LowTopScene::kF, LowTopScene::kCx, LowTopScene::kCy, scene.mount);
  OrganizedSeededRegionGrowing<pcl::PointXYZL> fast;
  fast.setParameters(parameters);
  fast.setInputCloud(scene.cloud);
  fast.setInputNormals(normals);
  fast.setGroundPlane(plane);
  fast.setProjection(projection);
  fast.segment(region);
  organized = region.indices;
}

TEST(SeededRegionGrowing, LowTopJoinsTheFloorThroughItsRimWithoutAStepLimit) {
  const LowTopScene scene;
  ASSERT_EQ(scene.top.size(), 15U * 16U);
  pcl::Indices all(scene.cloud->size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<pcl::index_t>(i);
  // The scene is what it claims: floor-rim links exist, every distance clears r_g by 10 um.
  std::size_t rim_links = 0;
  for (const auto i : scene.floor)
    for (const auto j : scene.top) {
      const float distance =
          ((*scene.cloud)[i].getVector3fMap() - (*scene.cloud)[j].getVector3fMap()).norm();
      ASSERT_GT(std::abs(distance - 0.05F), 1e-5F) << i << " " << j;
      if (distance < 0.05F) {
        ASSERT_NEAR((*scene.cloud)[j].z, 0.045F, 1e-6F);  // only the rim reaches the floor
        ++rim_links;
      }
    }
  EXPECT_GT(rim_links, 16U);

  for (const SeedRule rule : {SeedRule::kBand, SeedRule::kClosest}) {
    pcl::Indices kdtree, organized;
    growLowTop(scene, 0.0, rule, kdtree, organized);  // the paper: joined
    EXPECT_EQ(kdtree, all);
    EXPECT_EQ(organized, all);
    growLowTop(scene, 0.05, rule, kdtree, organized);  // a limit above the 4.5 cm step
    EXPECT_EQ(kdtree, all);
    EXPECT_EQ(organized, all);
  }
}

TEST(SeededRegionGrowing, StepLimitSeparatesTheLowTop) {
  const LowTopScene scene;
  for (const SeedRule rule : {SeedRule::kBand, SeedRule::kClosest}) {
    for (const double max_step : {0.02, 0.04}) {
      pcl::Indices kdtree, organized;
      growLowTop(scene, max_step, rule, kdtree, organized);
      EXPECT_EQ(kdtree, scene.floor) << max_step;
      EXPECT_EQ(organized, scene.floor) << max_step;
    }
  }
  // Below the rim-top step (1.5 cm) the rim is cut off from the top as well; the floor
  // (steps of 0) stays one region.
  pcl::Indices kdtree, organized;
  growLowTop(scene, 0.01, SeedRule::kBand, kdtree, organized);
  EXPECT_EQ(kdtree, scene.floor);
  EXPECT_EQ(organized, scene.floor);
}

// Noisy ground as the greenhouse frames give it: half the pixels fail Eq. 18 (ii), so nearly
// every candidate is a border and the grid leaves hundreds of components that only links
// across gaps join. The organized grower's skipping of same-component runs and its one test
// per pair must find the kd-tree grower's region exactly. Camera as in LowTopScene, 160 x 80
// pixels, depth noise of 1 cm (seeded).
TEST(OrganizedSeededRegionGrowing, SpeckledFloorGivesTheKdTreeRegion) {
  constexpr int kWidth = 160, kHeight = 80;
  constexpr float kF = 100.0F, kCx = 79.25F, kCy = 39.25F;
  Eigen::Isometry3f mount = Eigen::Isometry3f::Identity();
  mount.linear() = Eigen::Vector3f(1.0F, -1.0F, -1.0F).asDiagonal();
  mount.translation() = Eigen::Vector3f(0.8F, 0.0F, 1.0F);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> noise(-0.01F, 0.01F), coin(0.0F, 1.0F);
  auto cloud = pcl::make_shared<Cloud>();
  auto normals = verticalNormals(static_cast<std::size_t>(kWidth) * kHeight);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) {
      const float depth = 1.0F + noise(rng);
      const Eigen::Vector3f p =
          mount * Eigen::Vector3f((u - kCx) / kF * depth, (v - kCy) / kF * depth, depth);
      if (coin(rng) < 0.55F) {  // rho = 0.5 < rho_min: not a candidate
        auto& normal = (*normals)[cloud->size()];
        normal.normal_x = 0.866F;
        normal.normal_z = 0.5F;
      }
      cloud->push_back(point(p.x(), p.y(), p.z()));
    }
  cloud->width = kWidth;
  cloud->height = kHeight;
  GroundPlane plane;
  plane.normal = Eigen::Vector3f::UnitZ();
  OrganizedProjection projection;
  projection.set(kF, kF, kCx, kCy, mount);

  for (const double max_step : {0.0, 0.006}) {
    GreenSegParameters parameters;
    parameters.max_step = max_step;
    parameters.r_growing = 0.025;  // gaps of one or two pixels break the grid, not the region
    pcl::PointIndices reference_region, organized_region;
    SeededRegionGrowing<pcl::PointXYZL> reference;
    reference.setParameters(parameters);
    reference.setInputCloud(cloud);
    reference.setInputNormals(normals);
    reference.setGroundPlane(plane);
    reference.segment(reference_region);
    OrganizedSeededRegionGrowing<pcl::PointXYZL> organized;
    organized.setParameters(parameters);
    organized.setInputCloud(cloud);
    organized.setInputNormals(normals);
    organized.setGroundPlane(plane);
    organized.setProjection(projection);
    organized.segment(organized_region);
    // The scene is what it claims: most candidates are borders, the region is most of them.
    EXPECT_GT(organized.getBorderCount(), 4000U) << max_step;
    EXPECT_GT(reference_region.indices.size(), 3000U) << max_step;
    EXPECT_EQ(organized_region.indices, reference_region.indices) << max_step;
    EXPECT_EQ(organized.getSeedIndex(), reference.getSeedIndex()) << max_step;
    // Indices in any order: the region is still in index order, the seed the same point.
    auto reversed = pcl::make_shared<pcl::Indices>(cloud->size());
    for (std::size_t k = 0; k < reversed->size(); ++k)
      (*reversed)[k] = static_cast<pcl::index_t>(reversed->size() - 1 - k);
    organized.setIndices(reversed);
    pcl::PointIndices reversed_region;
    organized.segment(reversed_region);
    EXPECT_EQ(reversed_region.indices, reference_region.indices) << max_step;
    EXPECT_EQ(organized.getSeedIndex(), reference.getSeedIndex()) << max_step;
  }
}

TEST(SeededRegionGrowing, NoCandidatesGiveNoRegion) {
  auto cloud = pcl::make_shared<Cloud>();
  SeededRegionGrowing<pcl::PointXYZL> growing;
  growing.setInputCloud(cloud);
  pcl::PointIndices region;
  growing.segment(region);
  EXPECT_TRUE(region.indices.empty());
  EXPECT_EQ(growing.getSeedIndex(), -1);
}

TEST(LabelFuser, Eq20And21) {
  auto cloud = pcl::make_shared<Cloud>();
  const Label base[] = {Label::kGround,   Label::kGround, Label::kGround, Label::kGround,
                        Label::kObstacle, Label::kAbove,  Label::kNoise,  Label::kUnknown};
  for (int k = 0; k < 8; ++k) {
    auto p = point(static_cast<float>(k), 0.0F, 0.0F);
    p.label = toValue(base[k]);
    cloud->push_back(p);
  }
  cloud->width = 4;
  cloud->height = 2;
  auto normals = verticalNormals(cloud->size());
  (*normals)[1].curvature = 0.1F;  // rejected, smooth enough: obstacle
  (*normals)[2].curvature = 0.3F;  // rejected, scatter: noise
  (*normals)[3].normal_x = std::numeric_limits<float>::quiet_NaN();  // too few neighbours: noise
  pcl::PointIndices region;
  region.indices = {0};

  LabelFuser<pcl::PointXYZL> fuser;
  fuser.setInputCloud(cloud);
  fuser.setInputNormals(normals);
  fuser.setVerifiedGround(region);
  fuser.setKappaNoise(0.25F);
  Cloud out;
  fuser.filter(out);
  ASSERT_EQ(out.width, 4U);
  ASSERT_EQ(out.height, 2U);
  const Label expected[] = {Label::kGround,   Label::kObstacle, Label::kNoise, Label::kNoise,
                            Label::kObstacle, Label::kAbove,    Label::kNoise, Label::kUnknown};
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(out[k].label, toValue(expected[k])) << k;
  }
  EXPECT_EQ(fuser.getObstacleIndices(), (pcl::Indices{1, 2, 3, 4}));  // Eq. 21 as written

  fuser.setObstaclesIncludeNoise(false);
  fuser.filter(out);
  EXPECT_EQ(fuser.getObstacleIndices(), (pcl::Indices{1, 4}));

  // kappa_noise = 1/3: every rejected point with a surface is an obstacle.
  fuser.setKappaNoise(1.0F / 3.0F);
  fuser.filter(out);
  EXPECT_EQ(out[2].label, toValue(Label::kObstacle));
  EXPECT_EQ(out[3].label, toValue(Label::kNoise));
}

}  // namespace
}  // namespace pcl_greenseg::test
