#include <gtest/gtest.h>

#include <cmath>

#include "pcl_greenseg/features/local_surface_estimation.h"
#include "synthetic_scenes.h"

namespace pcl_greenseg::test {
namespace {

constexpr float kStep = 0.012F;

int bruteForceCount(const Cloud& cloud, const pcl::PointXYZL& q, float r) {
  int count = 0;
  for (const auto& p : cloud)
    if ((p.getVector3fMap() - q.getVector3fMap()).squaredNorm() <= r * r) ++count;
  return count;
}

TEST(LocalSurfaceEstimation, FlatFloorHasVerticalNormalsZeroCurvatureExactCounts) {
  auto cloud = pcl::make_shared<Cloud>();
  addFloor(*cloud, 0.5F, 1.0F, -0.2F, 0.2F, kStep);
  finishUnorganized(*cloud);
  LocalSurfaceEstimation<pcl::PointXYZL> estimation;
  estimation.setInputCloud(cloud);
  estimation.setRadiusSearch(0.05);
  estimation.setMinNeighbours(30);
  pcl::PointCloud<pcl::Normal> normals;
  estimation.compute(normals);
  ASSERT_EQ(normals.size(), cloud->size());
  const auto& counts = estimation.getNeighbourCounts();
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    ASSERT_EQ(counts[i], bruteForceCount(*cloud, (*cloud)[i], 0.05F)) << i;
    if (counts[i] < 30) {
      EXPECT_TRUE(std::isnan(normals[i].normal_z));  // corners of the patch
      continue;
    }
    ASSERT_NEAR(normals[i].normal_z, 1.0F, 1e-6);
    ASSERT_NEAR(normals[i].curvature, 0.0F, 1e-6);
  }
  // An interior point sees the lattice points within 0.05 / 0.012 = 4.17 steps: 57.
  EXPECT_EQ(counts[static_cast<std::size_t>(10 * 43 + 20)], 57);
}

TEST(LocalSurfaceEstimation, NeighbourhoodIsOverTheSurfaceNotTheIndices) {
  auto cloud = pcl::make_shared<Cloud>();
  addFloor(*cloud, 0.5F, 1.0F, -0.2F, 0.2F, kStep);
  finishUnorganized(*cloud);
  auto query = pcl::make_shared<pcl::Indices>(pcl::Indices{10 * 43 + 20});
  LocalSurfaceEstimation<pcl::PointXYZL> estimation;
  estimation.setInputCloud(cloud);
  estimation.setIndices(query);
  estimation.setRadiusSearch(0.05);
  pcl::PointCloud<pcl::Normal> normals;
  estimation.compute(normals);
  ASSERT_EQ(normals.size(), 1U);
  EXPECT_EQ(estimation.getNeighbourCounts()[0], 57);
  EXPECT_NEAR(normals[0].normal_z, 1.0F, 1e-6);

  // Restricting the surface to P_valid shrinks N_i below n_neighbors: no surface.
  auto valid = pcl::make_shared<pcl::Indices>();
  for (int i = 0; i < static_cast<int>(cloud->size()); i += 3) valid->push_back(i);
  valid->push_back(10 * 43 + 20);
  estimation.setSurfaceIndices(valid);
  estimation.compute(normals);
  EXPECT_LT(estimation.getNeighbourCounts()[0], 30);
  EXPECT_TRUE(std::isnan(normals[0].normal_x));
  EXPECT_TRUE(std::isnan(normals[0].curvature));
}

TEST(LocalSurfaceEstimation, ComputeAlignedLaysNormalsOutPerInputPoint) {
  auto cloud = pcl::make_shared<Cloud>();
  addFloor(*cloud, 0.5F, 1.0F, -0.2F, 0.2F, kStep);
  cloud->width = 43;
  cloud->height = static_cast<std::uint32_t>(cloud->size() / 43);
  ASSERT_EQ(static_cast<std::size_t>(cloud->width) * cloud->height, cloud->size());
  LocalSurfaceEstimation<pcl::PointXYZL> estimation;
  estimation.setInputCloud(cloud);
  estimation.setIndices(pcl::make_shared<pcl::Indices>(pcl::Indices{10 * 43 + 20, 5}));
  estimation.setRadiusSearch(0.05);
  pcl::PointCloud<pcl::Normal> normals;
  std::vector<std::uint32_t> counts;
  estimation.computeAligned(normals, &counts);
  ASSERT_EQ(normals.size(), cloud->size());
  EXPECT_EQ(normals.width, cloud->width);
  EXPECT_EQ(normals.height, cloud->height);
  EXPECT_NEAR(normals[10 * 43 + 20].normal_z, 1.0F, 1e-6);
  EXPECT_EQ(counts[10 * 43 + 20], 57U);
  EXPECT_GT(counts[5], 0U);                      // an edge point: half a disc
  EXPECT_TRUE(std::isnan(normals[6].normal_z));  // not asked for
  EXPECT_EQ(counts[6], 0U);
}

TEST(LocalSurfaceEstimation, EdgeAndScatterHaveCurvature) {
  auto cloud = pcl::make_shared<Cloud>();
  addFloor(*cloud, 0.5F, 1.0F, -0.2F, 0.2F, kStep);
  // A vertical wall along x = 0.8 (y in [-0.2, 0.2], z in [0, 0.2]).
  for (float z = kStep; z <= 0.2F; z += kStep)
    for (float y = -0.2F; y <= 0.2001F; y += kStep) cloud->push_back(point(0.8F + 0.003F, y, z));
  addScatter(*cloud, 400, 1.5F, 1.6F, 0.0F, 0.1F, 0.0F, 0.1F);
  finishUnorganized(*cloud);
  auto query = pcl::make_shared<pcl::Indices>();
  query->push_back(static_cast<int>(std::lround((0.8F - 0.5F) / kStep)) +
                   16 * 43);                              // at the wall's foot
  query->push_back(static_cast<int>(cloud->size()) - 1);  // inside the scatter
  LocalSurfaceEstimation<pcl::PointXYZL> estimation;
  estimation.setInputCloud(cloud);
  estimation.setIndices(query);
  estimation.setRadiusSearch(0.05);
  pcl::PointCloud<pcl::Normal> normals;
  estimation.compute(normals);
  EXPECT_GT(normals[0].curvature, 0.05F);
  EXPECT_GT(normals[1].curvature, 0.15F);  // isotropic scatter tends to 1/3
  EXPECT_LE(normals[1].curvature, 1.0F / 3.0F + 1e-6F);
}

TEST(LocalSurfaceEstimation, IdenticalPointsHaveNoSurface) {
  auto cloud = pcl::make_shared<Cloud>();
  for (int k = 0; k < 100; ++k) cloud->push_back(point(1.0F, 0.0F, 0.0F));
  finishUnorganized(*cloud);
  LocalSurfaceEstimation<pcl::PointXYZL> estimation;
  estimation.setInputCloud(cloud);
  estimation.setRadiusSearch(0.05);
  pcl::PointCloud<pcl::Normal> normals;
  estimation.compute(normals);
  ASSERT_EQ(normals.size(), 100U);
  EXPECT_EQ(estimation.getNeighbourCounts()[0], 100);
  EXPECT_TRUE(std::isnan(normals[0].normal_z));
}

}  // namespace
}  // namespace pcl_greenseg::test
