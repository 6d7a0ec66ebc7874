#include <gtest/gtest.h>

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

}  // namespace
}  // namespace pcl_greenseg::test
