// CentroidGrid: the voxel paths' fixed-radius search, against brute force and against the
// kd-tree (pcl::KdTreeFLANN) it replaced.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include <pcl/kdtree/kdtree_flann.h>

#include "pcl_greenseg/features/centroid_grid.h"

namespace {

using pcl_greenseg::CentroidGrid;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

/// Points on a tilted floor with 1 cm noise around (2, 0, 0), a few clusters of
/// duplicates, points far away (beyond the grid's 10 km) and NaN.
Cloud scatter(std::size_t n, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> across(-0.6F, 0.6F), noise(-0.01F, 0.01F);
  Cloud cloud;
  for (std::size_t k = 0; k < n; ++k) {
    pcl::PointXYZ p;
    p.x = 2.0F + across(random);
    p.y = across(random);
    p.z = 0.1F * p.x + noise(random);
    if (k % 97 == 5) p = cloud[k - 1];  // the same centroid twice
    if (k % 211 == 7) p.x = 3.0e4F;     // beyond the outermost cube
    if (k % 223 == 9) p.y = std::numeric_limits<float>::quiet_NaN();
    cloud.push_back(p);
  }
  return cloud;
}

/// What the grid visits for q, in visiting order.
std::vector<std::uint32_t> visited(const CentroidGrid& grid, const Eigen::Vector3f& q) {
  std::vector<std::uint32_t> found;
  grid.forEachWithin(q, [&](std::uint32_t j, float) { found.push_back(j); });
  return found;
}

TEST(CentroidGrid, FindsExactlyThePointsCloserThanTheRadius) {
  const Cloud cloud = scatter(4000, 3);
  for (const double radius : {0.05, 0.02, 0.013}) {
    CentroidGrid grid;
    grid.build(cloud, radius);
    const auto r2 = static_cast<float>(radius * radius);
    std::size_t total = 0;
    for (std::size_t v = 0; v < cloud.size(); v += 7) {
      const Eigen::Vector3f q = cloud[v].getVector3fMap();
      std::vector<std::uint32_t> expected;
      for (std::size_t j = 0; j < cloud.size(); ++j) {
        const float dx = q.x() - cloud[j].x, dy = q.y() - cloud[j].y, dz = q.z() - cloud[j].z;
        if (dx * dx + dy * dy + dz * dz < r2) expected.push_back(static_cast<std::uint32_t>(j));
      }
      std::vector<std::uint32_t> found = visited(grid, q);
      std::sort(found.begin(), found.end());
      ASSERT_EQ(found, expected) << "radius " << radius << ", point " << v;
      total += found.size();
    }
    EXPECT_GT(total, cloud.size() / 7) << "the queries find more than themselves";
  }
}

TEST(CentroidGrid, AnswersAsTheKdTreeItReplaced) {
  const Cloud raw = scatter(3000, 5);
  Cloud cloud;  // FLANN takes finite points only
  for (const auto& p : raw)
    if (std::isfinite(p.y)) cloud.push_back(p);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud.makeShared());
  CentroidGrid grid;
  grid.build(cloud, 0.05);
  pcl::Indices found;
  std::vector<float> distances;
  for (std::size_t v = 0; v < cloud.size(); ++v) {
    tree.radiusSearch(cloud[v], 0.05, found, distances);
    std::vector<std::pair<std::uint32_t, float>> theirs, ours;
    for (std::size_t k = 0; k < found.size(); ++k)
      theirs.emplace_back(static_cast<std::uint32_t>(found[k]), distances[k]);
    grid.forEachWithin(cloud[v].getVector3fMap(),
                       [&](std::uint32_t j, float d2) { ours.emplace_back(j, d2); });
    std::sort(theirs.begin(), theirs.end());
    std::sort(ours.begin(), ours.end());
    ASSERT_EQ(ours.size(), theirs.size()) << v;
    for (std::size_t k = 0; k < ours.size(); ++k) {
      EXPECT_EQ(ours[k].first, theirs[k].first) << v;
      EXPECT_NEAR(ours[k].second, theirs[k].second, 1e-9F) << v;
    }
  }
}

TEST(CentroidGrid, VisitsInTheSameOrderWhateverTheBuildBefore) {
  const Cloud cloud = scatter(2000, 7);
  CentroidGrid fresh, reused;
  reused.build(scatter(5000, 9), 0.02);  // other points, another radius: buffers kept
  reused.build(cloud, 0.05);
  fresh.build(cloud, 0.05);
  EXPECT_EQ(reused.size(), cloud.size());
  for (std::size_t v = 0; v < cloud.size(); v += 13) {
    const Eigen::Vector3f q = cloud[v].getVector3fMap();
    EXPECT_EQ(visited(fresh, q), visited(reused, q)) << v;
  }
}

TEST(CentroidGrid, EmptyAndNaNFindNothing) {
  CentroidGrid grid;
  grid.build(Cloud(), 0.05);
  EXPECT_EQ(grid.size(), 0U);
  EXPECT_TRUE(visited(grid, Eigen::Vector3f(0.0F, 0.0F, 0.0F)).empty());
  grid.build(scatter(500, 11), 0.05);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(visited(grid, Eigen::Vector3f(nan, 0.0F, 0.0F)).empty());
  EXPECT_TRUE(visited(grid, Eigen::Vector3f(-5.0e4F, 0.0F, 0.0F)).empty());
}

}  // namespace
