// The five methods of GreenSegPipeline on one ray-cast depth image whose every pixel is
// known: a floor and a 20 cm box, seen from 0.6 m at 35 degrees down. Where the methods
// agree (the floor, the box above h_ground) and where they must differ (the box's lowest
// 12 cm, inside the plane band) is the point of the comparison.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"
#include "ray_cast_scene.h"

namespace pcl_greenseg::test {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZL>;

const Eigen::Isometry3f kMount = fromXyzRpy(0.0, 0.0, 0.6, 0.0, 35.0, 0.0).cast<float>();
const Box kBox = {{1.0F, -0.15F, 0.0F}, {1.25F, 0.15F, 0.2F}};

const Cloud& scene() {
  static const Cloud cloud = renderDepth(PinholeImage{}, kMount, {kBox});
  return cloud;
}

bool onBox(const pcl::PointXYZL& p) {
  const float e = 1e-3F;
  return p.x > kBox.lo.x() - e && p.x < kBox.hi.x() + e && p.y > kBox.lo.y() - e &&
         p.y < kBox.hi.y() + e && p.z > e;
}

/// Shares of each part of the scene that a method labels ground / obstacle.
struct Tally {
  std::size_t floor = 0, floor_ground = 0;
  std::size_t box_high = 0, box_high_obstacle = 0;  ///< box points above h_ground
  std::size_t box_low = 0, box_low_ground = 0;      ///< box points inside the band
};

Tally run(Method method, GreenSegResult& result) {
  GreenSegPipeline pipeline(GreenSegParameters(), method);
  pipeline.setExtrinsics(kMount);
  pipeline.compute(scene(), result);
  Tally tally;
  for (const auto& p : *result.cloud) {
    if (!std::isfinite(p.z) || p.label == toValue(Label::kUnknown)) continue;
    const Label label = labelFromValue(p.label);
    if (onBox(p)) {
      if (p.z > 0.13F) {
        ++tally.box_high;
        tally.box_high_obstacle += label == Label::kObstacle ? 1 : 0;
      } else if (p.z < 0.10F && p.z > 0.02F) {
        ++tally.box_low;
        tally.box_low_ground += label == Label::kGround ? 1 : 0;
      }
    } else if (std::abs(p.z) < 1e-3F) {
      ++tally.floor;
      tally.floor_ground += label == Label::kGround ? 1 : 0;
    }
  }
  return tally;
}

double share(std::size_t part, std::size_t whole) {
  return whole == 0 ? 0.0 : static_cast<double>(part) / static_cast<double>(whole);
}

class EveryMethod : public ::testing::TestWithParam<Method> {};

TEST_P(EveryMethod, KeepsTheImageAndLabelsTheFloorAndTheBoxTop) {
  GreenSegResult result;
  const Tally t = run(GetParam(), result);
  const std::string name = toString(GetParam());
  EXPECT_EQ(result.method, name);
  EXPECT_EQ(result.cloud->width, scene().width);
  EXPECT_EQ(result.cloud->height, scene().height);
  std::size_t counted = 0;
  for (std::size_t count : result.label_counts) counted += count;
  EXPECT_EQ(counted, scene().size());  // every point exactly one label
  ASSERT_GT(t.floor, 20000U);
  ASSERT_GT(t.box_high, 1000U);
  ASSERT_GT(t.box_low, 500U);
  // GreenSeg gives up a halo of floor within r of the box (Eq. 21); OMPS loses the image
  // border, where the integral-image normals are undefined (the smoothing window).
  EXPECT_GT(share(t.floor_ground, t.floor),
            GetParam() == Method::kOrganizedMultiPlane ? 0.80 : 0.93)
      << name;
  EXPECT_GT(share(t.box_high_obstacle, t.box_high), 0.95) << name;
  // PCL's comparators' obstacle cloud is exactly their obstacle-labelled points (GreenSeg's
  // P_obs^RG of Eq. 21 also holds the rejected ground it promoted); the column scan's, as
  // Intel's node publishes it, only the confident ones: its "elevated" points are labelled
  // obstacle but stay out.
  if (GetParam() == Method::kColumnScan) {
    EXPECT_GT(result.obstacle_indices.size(), 0U);
    EXPECT_LT(result.obstacle_indices.size(), result.label_counts[toValue(Label::kObstacle)]);
    for (const auto i : result.obstacle_indices)
      EXPECT_EQ((*result.cloud)[i].label, toValue(Label::kObstacle));
  } else if (GetParam() != Method::kGreenSeg) {
    EXPECT_EQ(result.obstacle_indices.size(), result.label_counts[toValue(Label::kObstacle)]);
  }

  GreenSegResult again;
  run(GetParam(), again);
  for (std::size_t i = 0; i < scene().size(); ++i)
    ASSERT_EQ((*again.cloud)[i].label, (*result.cloud)[i].label) << name << " point " << i;
}

INSTANTIATE_TEST_SUITE_P(Methods, EveryMethod,
                         ::testing::Values(Method::kGreenSeg, Method::kBase, Method::kColumnScan,
                                           Method::kSacPlane, Method::kOrganizedMultiPlane),
                         [](const auto& info) { return toString(info.param); });

TEST(Methods, OnlyTheBandMethodsCallTheBoxFootGround) {
  // Eq. 6 and SACSegmentation's threshold both take every point within h_ground = 12 cm of
  // the plane as ground, the box's foot included; verification, the column scan's step
  // logic and the plane region of OMPS do not.
  GreenSegResult result;
  for (const Method method : {Method::kBase, Method::kSacPlane}) {
    const Tally t = run(method, result);
    EXPECT_EQ(t.box_low_ground, t.box_low) << toString(method);
  }
  for (const Method method :
       {Method::kGreenSeg, Method::kColumnScan, Method::kOrganizedMultiPlane}) {
    const Tally t = run(method, result);
    EXPECT_LT(share(t.box_low_ground, t.box_low), 0.10) << toString(method);
  }
}

TEST(Methods, NamesRoundTrip) {
  for (const Method method : {Method::kGreenSeg, Method::kBase, Method::kColumnScan,
                              Method::kSacPlane, Method::kOrganizedMultiPlane}) {
    Method parsed = Method::kGreenSeg;
    ASSERT_TRUE(fromString(toString(method), parsed));
    EXPECT_EQ(parsed, method);
    EXPECT_NE(methodNames().find(toString(method)), std::string::npos);
  }
  Method untouched = Method::kBase;
  EXPECT_FALSE(fromString("ransac", untouched));
  EXPECT_EQ(untouched, Method::kBase);
}

TEST(Methods, ImageMethodsRefuseUnorganizedClouds) {
  Cloud flat = scene();
  flat.width = static_cast<std::uint32_t>(flat.size());
  flat.height = 1;
  GreenSegResult result;
  for (const Method method : {Method::kColumnScan, Method::kOrganizedMultiPlane}) {
    GreenSegPipeline pipeline(GreenSegParameters(), method);
    pipeline.setExtrinsics(kMount);
    EXPECT_THROW(pipeline.compute(flat, result), std::runtime_error) << toString(method);
  }
  GreenSegPipeline sac(GreenSegParameters(), Method::kSacPlane);  // any cloud
  sac.setExtrinsics(kMount);
  EXPECT_NO_THROW(sac.compute(flat, result));
  EXPECT_GT(result.label_counts[toValue(Label::kGround)], 20000U);
}

TEST(Methods, OrganizedMultiPlaneRefusesImagesSmallerThanItsSmoothingWindow) {
  Cloud strip = scene();
  strip.resize(64 * 9);  // the first 9 rows of the scene
  strip.width = 64;
  strip.height = 9;
  GreenSegPipeline pipeline(GreenSegParameters(), Method::kOrganizedMultiPlane);
  pipeline.setExtrinsics(kMount);
  GreenSegResult result;
  try {
    pipeline.compute(strip, result);
    ADD_FAILURE() << "a 64 x 9 image went through";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(),
                 "method organized_multiplane needs an image of at least 21 x 21 pixels, this "
                 "one is 64 x 9");
  }
}

TEST(Methods, ColumnScanParametersAreValidatedAndUsed) {
  GreenSegPipeline pipeline(GreenSegParameters(), Method::kColumnScan);
  ColumnScanParameters bad;
  bad.max_surface_height = -1.0;
  EXPECT_THROW(pipeline.setColumnScanParameters(bad), std::invalid_argument);
  // The shipped preset's robot_height of 2 m and 5 cm band: the same floor, a different
  // cut between ground and the box's foot (5 cm instead of 12 cm).
  pipeline.setExtrinsics(kMount);
  pipeline.setColumnScanParameters(ColumnScanParameters::shipped());
  GreenSegResult shipped, table2;
  pipeline.compute(scene(), shipped);
  pipeline.clearColumnScanParameters();
  pipeline.compute(scene(), table2);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < scene().size(); ++i)
    differ += (*shipped.cloud)[i].label != (*table2.cloud)[i].label ? 1 : 0;
  EXPECT_GT(differ, 0U);
}

}  // namespace
}  // namespace pcl_greenseg::test
