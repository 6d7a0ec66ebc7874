#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "pcl_greenseg/label_fuser.h"
#include "pcl_greenseg/labels.h"
#include "pcl_greenseg/seeded_region_growing.h"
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
