#include <gtest/gtest.h>

#include <limits>

#include "pcl_greenseg/filters/range_filter.h"
#include "synthetic_scenes.h"

namespace pcl_greenseg::test {
namespace {

TEST(RangeFilter, CameraDepthAndRadialDistance) {
  auto cloud = pcl::make_shared<Cloud>();
  // Camera 0.5 m up, looking along +x (optical z = base x).
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  pose.translation() = Eigen::Vector3f(0, 0, 0.5F);
  cloud->push_back(point(1.0F, 0.0F, 0.0F));   // depth 1.0, radial 1.0: kept
  cloud->push_back(point(0.2F, 0.0F, 0.0F));   // depth 0.2 < 0.3: out
  cloud->push_back(point(3.5F, 0.0F, 0.0F));   // depth 3.5 > 3.0: out
  cloud->push_back(point(0.35F, 0.0F, 1.0F));  // depth 0.35, radial 0.35: kept
  cloud->push_back(point(0.31F, 1.0F, 0.0F));  // depth 0.31, radial 1.05: kept
  cloud->push_back(point(0.4F, 0.0F, -2.0F));  // depth 0.4, radial 0.4: kept
  cloud->push_back(nanPoint());                // never kept
  cloud->push_back(point(0.32F, 0.0F, 0.5F));  // depth 0.32 ok, radial 0.32 ok: kept
  finishUnorganized(*cloud);

  RangeFilter<pcl::PointXYZL> filter(true);
  filter.setInputCloud(cloud);
  filter.setCameraPose(pose);
  filter.setDistanceLimits(0.3F, 3.0F);
  filter.setRadialMinDistance(0.3F);
  pcl::Indices kept;
  filter.filter(kept);
  EXPECT_EQ(kept, (pcl::Indices{0, 3, 4, 5, 7}));
  EXPECT_EQ(*filter.getRemovedIndices(), (pcl::Indices{1, 2, 6}));

  // Eq. 2 alone: the point 0.32 m from the robot in xy now falls inside d_min.
  filter.setRadialMinDistance(0.34F);
  filter.filter(kept);
  EXPECT_EQ(kept, (pcl::Indices{0, 3, 4, 5}));

  filter.setNegative(true);
  filter.filter(kept);
  EXPECT_EQ(kept, (pcl::Indices{1, 2, 7}));  // NaN is removed in both polarities

  // Range from the camera centre instead of optical depth.
  filter.setNegative(false);
  filter.setDistanceReference(DistanceReference::kRange);
  filter.setRadialMinDistance(0.0F);
  filter.setDistanceLimits(0.0F, 1.0F);
  filter.filter(kept);
  // (0.2,0,0) is 0.54 m from the camera, (0.35,0,1) 0.61 m, (1,0,0) 1.118 m.
  EXPECT_EQ(kept, (pcl::Indices{1, 3, 7}));
}

TEST(RangeFilter, KeepOrganizedKeepsShapeAndLabels) {
  auto cloud = pcl::make_shared<Cloud>();
  for (int k = 0; k < 6; ++k) {
    auto p = point(0.5F * static_cast<float>(k), 0.0F, 0.0F);
    p.label = 7;
    cloud->push_back(p);
  }
  cloud->width = 3;
  cloud->height = 2;
  RangeFilter<pcl::PointXYZL> filter;
  filter.setInputCloud(cloud);
  filter.setDistanceReference(DistanceReference::kRange);
  filter.setDistanceLimits(0.3F, 3.0F);
  filter.setRadialMinDistance(0.0F);
  filter.setKeepOrganized(true);
  Cloud out;
  filter.filter(out);
  ASSERT_EQ(out.width, 3U);
  ASSERT_EQ(out.height, 2U);
  EXPECT_TRUE(std::isnan(out[0].x));
  EXPECT_FLOAT_EQ(out[1].x, 0.5F);
  EXPECT_EQ(out[0].label, 7U);
}

// Collecting the removed indices changes nothing of what is kept: the same points in order,
// kept and removed together the caller's index subset, in both polarities, with NaN and
// infinite points among them.
TEST(RangeFilter, KeptAndRemovedPartitionTheIndicesInBothPolarities) {
  auto cloud = pcl::make_shared<Cloud>();
  std::uint32_t state = 2024U;
  const auto next = [&state]() {
    state = state * 1664525U + 1013904223U;
    return static_cast<float>(state >> 8) / static_cast<float>(1U << 24);
  };
  for (int k = 0; k < 5000; ++k) {
    if (k % 17 == 0) {
      cloud->push_back(nanPoint());
      continue;
    }
    auto p = point(4.0F * next() - 0.5F, 2.0F * next() - 1.0F, 2.0F * next() - 1.0F);
    if (k % 101 == 0) p.y = std::numeric_limits<float>::infinity();
    cloud->push_back(p);
  }
  finishUnorganized(*cloud);
  auto subset = pcl::make_shared<pcl::Indices>();
  for (int k = 3; k < 5000; k += 2) subset->push_back(k);
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  pose.translation() = Eigen::Vector3f(0, 0, 0.5F);
  for (const bool negative : {false, true}) {
    RangeFilter<pcl::PointXYZL> plain, collecting(true);
    for (auto* filter : {&plain, &collecting}) {
      filter->setInputCloud(cloud);
      filter->setIndices(subset);
      filter->setCameraPose(pose);
      filter->setDistanceLimits(0.3F, 3.0F);
      filter->setRadialMinDistance(0.3F);
      filter->setNegative(negative);
    }
    pcl::Indices kept = {42}, reference;  // a stale index must not survive
    plain.filter(kept);
    collecting.filter(reference);
    EXPECT_EQ(kept, reference);
    EXPECT_GT(reference.size(), 300U);
    EXPECT_EQ(reference.size() + collecting.getRemovedIndices()->size(), subset->size());
    for (const auto i : kept) EXPECT_TRUE((*cloud)[i].getVector3fMap().allFinite());
  }
}

}  // namespace
}  // namespace pcl_greenseg::test
