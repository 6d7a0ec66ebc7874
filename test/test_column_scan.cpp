// The paper's baseline, Intel's column scan (its Monitor.cpp; every behaviour in
// docs/baseline.md), on hand-built image columns whose answer follows from the package's
// algorithm, and once on a real frame. A column is written bottom row first: pixel k sits in
// image row height - 1 - k, at horizontal distance d = 0.21 + 0.02 k unless said otherwise.
// The built columns run with h_ground 0.12 m, 30 degrees, robot height 0.5 m and
// min_distance_to_ego 0.3 m (k 0-4 are nearer). Inclines: against the first pixel with a point
// 5 or more rows up (rows 6 and below have one), |dh / dd|, so a drop is steep like a rise.
// Expected labels are one character per pixel, bottom first:
// I invalid, U undefined, G ground, E elevated, O obstacle, A above, 0 unknown.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <pcl/common/point_tests.h>
#include <pcl/common/transforms.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/evaluation/evaluation.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "pcl_greenseg/segmentation/column_scan_segmentation.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"

namespace pcl_greenseg::test {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZL>;
using Column = std::vector<pcl::PointXYZL>;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

float distanceOf(int k) { return 0.21F + 0.02F * static_cast<float>(k); }

pcl::PointXYZL at(float d, float h, float azimuth_deg = 0.0F) {
  const float a = azimuth_deg * static_cast<float>(M_PI) / 180.0F;
  pcl::PointXYZL p;
  p.x = d * std::cos(a), p.y = d * std::sin(a), p.z = h, p.label = 0;
  return p;
}

/// n pixels at the standard distances with height h(k).
Column column(int n, const std::function<float(int)>& h, float azimuth_deg = 0.0F) {
  Column c;
  for (int k = 0; k < n; ++k) c.push_back(at(distanceOf(k), h(k), azimuth_deg));
  return c;
}

Column flat(int n, float azimuth_deg = 0.0F) {
  return column(
      n, [](int) { return 0.0F; }, azimuth_deg);
}

/// An organized cloud whose image column c is columns[c], bottom pixel in the last row.
Cloud::Ptr organized(const std::vector<Column>& columns) {
  const auto width = static_cast<std::uint32_t>(columns.size());
  const auto height = static_cast<std::uint32_t>(columns.front().size());
  auto cloud = pcl::make_shared<Cloud>(width, height);
  for (std::uint32_t c = 0; c < width; ++c)
    for (std::uint32_t k = 0; k < height; ++k) cloud->at(c, height - 1 - k) = columns[c][k];
  cloud->is_dense = false;
  return cloud;
}

std::size_t pixelOf(const Cloud& cloud, std::uint32_t c, int k) {
  return (cloud.height - 1 - static_cast<std::size_t>(k)) * cloud.width + c;
}

char code(ColumnScanLabel label) {
  switch (label) {
    case ColumnScanLabel::kUnknown:
      return '0';
    case ColumnScanLabel::kUndefined:
      return 'U';
    case ColumnScanLabel::kInvalid:
      return 'I';
    case ColumnScanLabel::kGround:
      return 'G';
    case ColumnScanLabel::kElevated:
      return 'E';
    case ColumnScanLabel::kObstacle:
      return 'O';
    case ColumnScanLabel::kAbove:
      return 'A';
  }
  return '?';
}

std::string rep(char c, int n) { return std::string(static_cast<std::size_t>(n), c); }

struct Result {
  std::vector<ColumnScanLabel> labels;
  std::vector<float> confidences;
  std::vector<float> inclines;
};

/// Table 2's three values and a 0.3 m minimum distance: the cascade of the built columns.
ColumnScanParameters builtColumnParameters() {
  ColumnScanParameters p;
  p.min_distance_to_ego = 0.3;
  return p;
}

Result run(const Cloud::Ptr& cloud,
           const ColumnScanParameters& parameters = builtColumnParameters(),
           const pcl::IndicesPtr& indices = nullptr) {
  ColumnScanSegmentation<pcl::PointXYZL> scan;
  scan.setParameters(parameters);
  scan.setInputCloud(cloud);
  if (indices) scan.setIndices(indices);
  Result result;
  EXPECT_TRUE(scan.segment(result.labels, result.confidences));
  EXPECT_EQ(result.labels.size(), cloud->size());
  EXPECT_EQ(result.confidences.size(), cloud->size());
  result.inclines = scan.getInclines();
  return result;
}

/// The labels of image column c, bottom pixel first.
std::string columnCodes(const Cloud& cloud, const Result& result, std::uint32_t c) {
  std::string codes;
  for (int k = 0; k < static_cast<int>(cloud.height); ++k)
    codes += code(result.labels[pixelOf(cloud, c, k)]);
  return codes;
}

TEST(ColumnScan, FlatFloorIsGroundBeyondTheMinimumDistance) {
  // Three columns at azimuths -20, 0, 20 degrees: d is sqrt(x^2 + y^2) (at 20 degrees the
  // pixel at d = 0.31 has x = 0.29 < d_min). Column 1 holds a NaN and a point 20 m below,
  // column 2 one 150 m up; the top row is a perfectly good floor point and still invalid.
  Column left = flat(30, -20.0F), middle = flat(30), right = flat(30, 20.0F);
  middle[12] = at(kNaN, kNaN);
  middle[17] = at(distanceOf(17), -20.0F);
  right[20] = at(distanceOf(20), 150.0F);
  const auto cloud = organized({left, middle, right});
  const Result result = run(cloud);
  EXPECT_EQ(columnCodes(*cloud, result, 0), "IIIII" + rep('G', 24) + "I");
  EXPECT_EQ(columnCodes(*cloud, result, 1),
            "IIIII" + rep('G', 7) + "U" + rep('G', 4) + "I" + rep('G', 11) + "I");
  EXPECT_EQ(columnCodes(*cloud, result, 2), "IIIII" + rep('G', 15) + "I" + rep('G', 8) + "I");
  for (float c : result.confidences) EXPECT_EQ(c, 0.0F);
}

TEST(ColumnScan, StepFaceIsObstacleAndTheColumnNeverReturnsToGround) {
  // Floor to k 29 (d 0.79); a vertical face at d 0.81 rising 2.5 cm per pixel to 20 cm
  // (k 30-37); its top at 0.2 m (k 38-47); floor again behind it at 6 cm (k 48-58).
  const auto cloud = organized({column(60, [](int k) {
    if (k < 30) return 0.0F;
    if (k < 38) return 0.025F * static_cast<float>(k - 29);
    return k < 48 ? 0.2F : 0.06F;
  })});
  for (int k = 30; k < 38; ++k) (*cloud)[pixelOf(*cloud, 0, k)].x = 0.81F;
  const Result result = run(cloud);
  // k 26 (d 0.73) is the first pixel whose 5-rows-up partner is on the face steeper than
  // 30 degrees (0.05 / 0.08); 7 of the 10 inclined pixels above it are steep and the face
  // passes 12 cm above k 26's own height within the look-ahead (0.12 / tan 30 = 0.208 m):
  // the column leaves the ground there, k 26 itself still ground (its confidence against
  // its own height is 0). k 27-29 sit on the floor height: off the ground with confidence 0
  // (unknown). Face pixels in the band get |h| / 0.12 (elevated), above it obstacle, and so
  // does the top; the floor behind is in the band again but the column stays off the ground.
  EXPECT_EQ(columnCodes(*cloud, result, 0),
            "IIIII" + rep('G', 22) + "000" + "EEEE" + "OOOO" + rep('O', 10) + rep('E', 11) + "I");
  EXPECT_NEAR(result.confidences[pixelOf(*cloud, 0, 31)], 0.05 / 0.12, 1e-6);
  EXPECT_EQ(result.confidences[pixelOf(*cloud, 0, 40)], 1.0F);
  EXPECT_NEAR(result.confidences[pixelOf(*cloud, 0, 50)], 0.06 / 0.12, 1e-6);
  EXPECT_EQ(result.confidences[pixelOf(*cloud, 0, 27)], 0.0F);
}

TEST(ColumnScan, RampWithinMaxInclineIsGroundASteeperOneIsNot) {
  // Both ramps start at d 0.615, between pixels 20 and 21.
  const auto ramp = [](float slope) {
    return column(50, [slope](int k) { return std::max(0.0F, slope * (distanceOf(k) - 0.615F)); });
  };
  const auto cloud = organized({ramp(0.4F), ramp(1.0F)});
  const Result result = run(cloud);
  // 21.8 degrees: ground to the top (0.22 m up, beyond h_ground: the floor is followed).
  EXPECT_EQ(columnCodes(*cloud, result, 0), "IIIII" + rep('G', 44) + "I");
  // 45 degrees: k 18 still sees 0.055 / 0.1 < tan 30; k 19 sees 0.075 / 0.1, and within the
  // look-ahead the ramp rises past 12 cm: the column leaves the ground at k 19 (ground
  // itself). k 20 lies at the floor height (unknown), the ramp below 10.8 cm is elevated,
  // above it obstacle.
  EXPECT_EQ(columnCodes(*cloud, result, 1),
            "IIIII" + rep('G', 15) + "0" + "EEEEE" + rep('O', 23) + "I");
}

TEST(ColumnScan, StepInsideTheBandStaysGroundTheLookAheadReachesOnlyItsDistance) {
  // A 10 cm step (inside the 12 cm band): face at d 0.71 (k 25-29, 2 cm per pixel), plateau
  // at 0.1 m from k 30 (d 0.81), and a 0.3 m obstacle from k 40 (d 1.01).
  const auto cloud = organized({column(60, [](int k) {
    if (k < 25) return 0.0F;
    if (k < 30) return 0.02F * static_cast<float>(k - 24);
    return k < 40 ? 0.1F : 0.3F;
  })});
  for (int k = 25; k < 30; ++k) (*cloud)[pixelOf(*cloud, 0, k)].x = 0.71F;
  const Result result = run(cloud);
  // k 22 (d 0.65) is steep against the face (0.06 / 0.06) with 7 steep of the 10 inclined
  // pixels above it (the flat plateau pixels have incline 0 and are passed over); its
  // look-ahead tests up to the first pixel past 0.65 + 0.208 m (k 33, d 0.87), short of the
  // obstacle at 1.01: nothing leaves the band, so the step is ground (the plateau becomes
  // the floor). k 35 is steep against the obstacle and sees it 0.2 m above itself: the
  // column leaves the ground there (k 35 still ground).
  EXPECT_EQ(columnCodes(*cloud, result, 0), "IIIII" + rep('G', 31) + "0000" + rep('O', 19) + "I");
}

TEST(ColumnScan, OverhangGetsTheInclineMarker) {
  // Floor to k 20 (d 0.61); higher in the image, pixels at d 0.40 (nearer by 0.13 > 0.05)
  // and 15 cm below the floor, still inside the surface band. A plain dh / |dd| would give
  // the floor pixels k 16-20 a negative incline (ground); the overhang marks them 1000.
  const auto cloud = organized({column(40, [](int k) { return k <= 20 ? 0.0F : -0.15F; })});
  for (int k = 21; k < 39; ++k) (*cloud)[pixelOf(*cloud, 0, k)].x = 0.40F;
  const Result result = run(cloud);
  for (int k = 16; k <= 20; ++k)
    EXPECT_EQ(result.inclines[pixelOf(*cloud, 0, k)], 1000.0F) << "k " << k;
  EXPECT_EQ(result.inclines[pixelOf(*cloud, 0, 15)], 0.0F);
  // k 16: the four inclined pixels above it are all steep, and the look-ahead meets the
  // -0.15 m pixels: it is the last ground pixel.
  EXPECT_EQ(columnCodes(*cloud, result, 0), "IIIII" + rep('G', 12) + "0000" + rep('O', 18) + "I");
}

TEST(ColumnScan, CliffFloorFarBelowTheRobotIsNotGround) {
  // Column 0: the visible floor is 0.5 m below base_link: the first band pixel's slope from
  // the origin is -0.5 / 0.31 < -tan 30, a cliff; no pixel above it is steep, so it is no
  // outlier either: the package records the floor at 100 m there and every pixel from it on
  // is off the ground by far more than h_ground -> obstacle (its CliffTest).
  // Column 1: 0.1 m below (slope -0.32): ground.
  const auto cloud =
      organized({column(30, [](int) { return -0.5F; }), column(30, [](int) { return -0.1F; })});
  const Result result = run(cloud);
  EXPECT_EQ(columnCodes(*cloud, result, 0), "IIIII" + rep('O', 24) + "I");
  EXPECT_EQ(columnCodes(*cloud, result, 1), "IIIII" + rep('G', 24) + "I");
}

TEST(ColumnScan, ADropAfterTheGroundIsAsSteepAsARise) {
  // A drop of 0.5 m at d 0.61 once ground is seen: k 15-19 see it 5 rows up, |-0.5 / 0.1| is
  // steep (the package takes the absolute incline), all four inclined pixels above k 15 are
  // steep, and the look-ahead meets the lower floor 0.5 m below k 15: the column leaves the
  // ground at k 15; the floor beyond the edge is unknown, the lower floor obstacle.
  const auto cloud = organized({column(30, [](int k) { return k < 20 ? 0.0F : -0.5F; })});
  const Result result = run(cloud);
  EXPECT_EQ(columnCodes(*cloud, result, 0), "IIIII" + rep('G', 11) + "0000" + rep('O', 9) + "I");
  EXPECT_NEAR(result.inclines[pixelOf(*cloud, 0, 15)], -5.0, 1e-5);
}

TEST(ColumnScan, OutliersStayGroundButBecomeTheFloor) {
  // Ghost pixels below a flat floor (multipath) at k 20 (22, 24, 26). A steep pixel with
  // fewer than 3 steep of the 10 inclined pixels above it is an outlier and stays ground, and
  // the package records its height as the floor like any ground pixel:
  // - 0.1 m ghosts (inside the band): at k 20 and at 20, 22 every pixel is ground; the floor
  //   after a ghost is 0.1 m above it, still in the band;
  // - one 0.2 m ghost at k 20: ground, and the floor 0.2 m above it is beyond h_ground:
  //   obstacle from k 21 to the top;
  // - 0.2 m ghosts at 20, 22, 24, 26: k 15 sees 4 steep pixels above (3 needed) and its
  //   look-ahead meets k 20 0.2 m below: the column leaves the ground at k 15; ghosts are
  //   0.2 / 0.12 -> obstacle, the floor between and behind them unknown.
  const auto withGhosts = [](const std::vector<int>& ghosts, float depth) {
    Column c = flat(40);
    for (int k : ghosts) c[k].z = -depth;
    return c;
  };
  const auto cloud = organized({withGhosts({20}, 0.1F), withGhosts({20, 22}, 0.1F),
                                withGhosts({20}, 0.2F), withGhosts({20, 22, 24, 26}, 0.2F)});
  const Result result = run(cloud);
  const std::string all_ground = "IIIII" + rep('G', 34) + "I";
  EXPECT_EQ(columnCodes(*cloud, result, 0), all_ground);
  EXPECT_EQ(columnCodes(*cloud, result, 1), all_ground);
  EXPECT_EQ(columnCodes(*cloud, result, 2), "IIIII" + rep('G', 16) + rep('O', 18) + "I");
  EXPECT_EQ(columnCodes(*cloud, result, 3),
            "IIIII" + rep('G', 11) + "0000" + "O0O0O0O" + rep('0', 12) + "I");
}

TEST(ColumnScan, AboveRobotHeightFadesToTheCeiling) {
  // Floor to k 29 (d 0.79), then points from 3 m away at rising heights. Between
  // robot_height 0.5 and the 3 m ceiling the confidence is (3 - h) / 2.5: > 0.9 obstacle,
  // else elevated; over 3 m above; 150 m is outside (-10, 100): invalid, but still the
  // incline partner of k 33. k 28 is steep against the 1.5 m point 5 rows up, and its
  // look-ahead tests the first pixel beyond 0.208 m, the 0.6 m point at d 3.0: the column
  // leaves the ground at k 28, so k 29 is unknown.
  const std::vector<float> heights = {0.6F, 0.7F, 0.8F, 1.5F, 2.5F, 2.95F, 3.05F, 10.0F, 150.0F};
  Column c = flat(40);
  for (int i = 0; i < 9; ++i) c[30 + i] = at(3.0F + 0.02F * static_cast<float>(i), heights[i]);
  const auto cloud = organized({c});
  const Result result = run(cloud);
  EXPECT_EQ(columnCodes(*cloud, result, 0), "IIIII" + rep('G', 24) + "0" + "OOEEEEAA" + "II");
  EXPECT_NEAR(result.confidences[pixelOf(*cloud, 0, 30)], 2.4 / 2.5, 1e-6);
  EXPECT_NEAR(result.confidences[pixelOf(*cloud, 0, 33)], 1.5 / 2.5, 1e-6);
  EXPECT_EQ(result.confidences[pixelOf(*cloud, 0, 36)], 0.0F);
  // With the shipped robot_height 2.0 (and 5 cm band, 15 degrees, 0.4 m), 0.6-1.5 m are
  // plain obstacles (step 5, confidence 1) and 2.5 m fades: (3 - 2.5) / 1 = 0.5.
  const Result shipped = run(cloud, ColumnScanParameters::shipped());
  const std::string codes = columnCodes(*cloud, shipped, 0);
  EXPECT_EQ(codes.substr(30), "OOOOEEAAII");
  EXPECT_EQ(codes.substr(0, 10), "IIIIIIIIII");  // d < 0.4 m
}

TEST(ColumnScan, WithNoPixelAboveTheInclineIsTheOverhangMarker) {
  // Pixels k 12-19 have no point: k 7-11 find no partner 5 or more rows up, and the package
  // then measures against the base_link origin (h 0, d 0), which is nearer by more than
  // 5 cm: 1000. k 6 finds k 11. Invalid pixels have inclines and are partners too: k 8,
  // moved to d 0.25 (nearer than d_min) and 5 cm up, gives k 3 (d 0.27) 0.05 / 0.02.
  Column c = flat(20);
  for (int k = 12; k < 20; ++k) c[k] = at(kNaN, kNaN);
  c[8] = at(0.25F, 0.05F);
  const auto cloud = organized({c});
  const Result result = run(cloud);
  for (int k = 7; k <= 11; ++k)
    EXPECT_EQ(result.inclines[pixelOf(*cloud, 0, k)], 1000.0F) << "k " << k;
  EXPECT_EQ(result.inclines[pixelOf(*cloud, 0, 6)], 0.0F);
  EXPECT_NEAR(result.inclines[pixelOf(*cloud, 0, 3)], 0.05 / 0.02, 1e-4);
}

TEST(ColumnScan, AFloorLookedUpNearerThanAnyRecordedOneIsTheLastHeight) {
  // min_distance_to_ego 0: the first band pixel (k 0, d 0.21, 0.5 m below base_link) is a
  // cliff, the floor is recorded at 100 m; a point higher in the image but only 0.1 m away
  // has no recorded distance at or below its own, so its floor is the height recorded last
  // (100 m, not base_link's 0): confidence 1, obstacle, where a 0 floor would give 0
  // (unknown).
  Column c = column(12, [](int) { return -0.5F; });
  c[8] = at(0.1F, 0.0F);
  const auto cloud = organized({c});
  ColumnScanParameters p = builtColumnParameters();
  p.min_distance_to_ego = 0.0;
  const Result result = run(cloud, p);
  EXPECT_EQ(columnCodes(*cloud, result, 0), rep('O', 11) + "I");
  EXPECT_EQ(result.confidences[pixelOf(*cloud, 0, 8)], 1.0F);
}

TEST(ColumnScan, ThePipelineFiltersNothingAndItsObstacleCloudIsTheConfidentOnes) {
  // The step face of StepFaceIsObstacle... beside a floor that reaches 4.2 m: as Intel's
  // node, -method column_scan scans every point (no Table 2 depth limits: floor beyond 3 m
  // is ground), and its obstacle cloud holds confidence > 0.9 only, not "elevated".
  Column face = column(200, [](int k) {
    if (k < 30) return 0.0F;
    if (k < 38) return 0.025F * static_cast<float>(k - 29);
    return k < 48 ? 0.2F : 0.06F;
  });
  for (int k = 30; k < 38; ++k) face[k].x = 0.81F;
  const auto cloud = organized({face, flat(200)});
  GreenSegPipeline pipeline(GreenSegParameters{}, Method::kColumnScan);
  pipeline.setExtrinsics(Eigen::Isometry3f::Identity());  // the cloud is in base_link
  GreenSegResult result;
  pipeline.compute(*cloud, result);
  const Result native = run(cloud, ColumnScanParameters::fromTable2(GreenSegParameters{}));
  for (int k = 0; k < 199; ++k) {
    const std::size_t i = pixelOf(*cloud, 1, k);
    const bool near = distanceOf(k) < 0.4F;  // the package's min_distance_to_ego
    EXPECT_EQ((*result.cloud)[i].label, toValue(near ? Label::kUnknown : Label::kGround)) << k;
  }
  std::size_t elevated = 0, confident = 0;
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    elevated += native.labels[i] == ColumnScanLabel::kElevated ? 1 : 0;
    confident += native.labels[i] == ColumnScanLabel::kObstacle ? 1 : 0;
  }
  ASSERT_GT(elevated, 0U);
  ASSERT_EQ(result.obstacle_indices.size(), confident);
  for (const auto i : result.obstacle_indices)
    EXPECT_EQ(native.labels[i], ColumnScanLabel::kObstacle);
}

TEST(ColumnScan, LabelMapping) {
  EXPECT_EQ(toLabel(ColumnScanLabel::kGround), Label::kGround);
  EXPECT_EQ(toLabel(ColumnScanLabel::kObstacle), Label::kObstacle);
  EXPECT_EQ(toLabel(ColumnScanLabel::kElevated), Label::kObstacle);
  EXPECT_EQ(toLabel(ColumnScanLabel::kAbove), Label::kAbove);
  EXPECT_EQ(toLabel(ColumnScanLabel::kUnknown), Label::kUnknown);
  EXPECT_EQ(toLabel(ColumnScanLabel::kUndefined), Label::kUnknown);
  EXPECT_EQ(toLabel(ColumnScanLabel::kInvalid), Label::kUnknown);
  EXPECT_EQ(static_cast<std::uint32_t>(ColumnScanLabel::kAbove), 6U);  // the original's values
  EXPECT_EQ(static_cast<std::uint32_t>(ColumnScanLabel::kGround), 3U);
}

TEST(ColumnScan, ParameterSets) {
  GreenSegParameters g;
  g.max_surface_height = 0.07;
  g.radial_min_distance = 0.45;
  g.max_incline = 12.0;
  g.robot_height = 1.1;
  g.min_distance_filtered = 0.9;  // not Eq. 2's d_min
  const ColumnScanParameters p = ColumnScanParameters::fromTable2(g);
  EXPECT_EQ(p.max_surface_height, 0.07);
  EXPECT_EQ(p.min_distance_to_ego, 0.4);  // not in Table 2: the package's own value
  EXPECT_EQ(p.max_incline, 12.0);
  EXPECT_EQ(p.robot_height, 1.1);
  const ColumnScanParameters table2 = ColumnScanParameters::fromTable2(GreenSegParameters{});
  EXPECT_EQ(table2.max_surface_height, 0.12);
  EXPECT_EQ(table2.min_distance_to_ego, 0.4);
  EXPECT_EQ(table2.max_incline, 30.0);
  EXPECT_EQ(table2.robot_height, 0.5);
  const ColumnScanParameters shipped = ColumnScanParameters::shipped();
  EXPECT_EQ(shipped.max_surface_height, 0.05);
  EXPECT_EQ(shipped.min_distance_to_ego, 0.4);
  EXPECT_EQ(shipped.max_incline, 15.0);
  EXPECT_EQ(shipped.robot_height, 2.0);
}

TEST(ColumnScan, ValidateNamesTheParameter) {
  EXPECT_EQ(validate(ColumnScanParameters{}), "");
  EXPECT_EQ(validate(ColumnScanParameters::shipped()), "");
  const std::map<std::string, std::function<void(ColumnScanParameters&)>> broken = {
      {"max_surface_height", [](ColumnScanParameters& p) { p.max_surface_height = 0.0; }},
      {"min_distance_to_ego", [](ColumnScanParameters& p) { p.min_distance_to_ego = -0.1; }},
      {"max_incline", [](ColumnScanParameters& p) { p.max_incline = 0.0; }},
      {"robot_height", [](ColumnScanParameters& p) { p.robot_height = 0.1; }},
  };
  for (const auto& [name, breakIt] : broken) {
    ColumnScanParameters p;
    breakIt(p);
    const std::string message = validate(p);
    EXPECT_NE(message.find(name), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos);
  }
  ColumnScanParameters p;
  p.max_incline = 90.0;
  EXPECT_NE(validate(p).find("max_incline"), std::string::npos);
  p = {};
  p.robot_height = 3.0;  // the confidence ramp of step 4 needs room below the ceiling
  EXPECT_NE(validate(p).find("robot_height"), std::string::npos);
  p = {};
  p.max_surface_height = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(validate(p).find("max_surface_height"), std::string::npos);
}

TEST(ColumnScan, PointsOutsideTheIndicesAreUndefined) {
  // A 0.3 m spike at k 15 throws column 0 off the ground; masked out, the floor is ground.
  Column spiked = flat(30);
  spiked[15].z = 0.3F;
  const auto cloud = organized({spiked, flat(30)});
  const Result plain = run(cloud);
  EXPECT_EQ(columnCodes(*cloud, plain, 0), "IIIII" + rep('G', 10) + "O" + rep('0', 13) + "I");

  auto indices = pcl::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < cloud->size(); ++i)
    if (i != pixelOf(*cloud, 0, 15) && i != pixelOf(*cloud, 1, 7) && i != pixelOf(*cloud, 1, 29))
      indices->push_back(static_cast<pcl::index_t>(i));
  const Result masked = run(cloud, builtColumnParameters(), indices);
  EXPECT_EQ(columnCodes(*cloud, masked, 0), "IIIII" + rep('G', 10) + "U" + rep('G', 13) + "I");
  // Row 0 is never scanned: undefined without a point (here: outside the indices), else
  // invalid.
  EXPECT_EQ(columnCodes(*cloud, masked, 1), "IIIIIGGUG" + rep('G', 20) + "U");
}

TEST(ColumnScan, RefusesUnorganizedInputAndBadParameters) {
  ColumnScanSegmentation<pcl::PointXYZL> scan;
  std::vector<ColumnScanLabel> labels(3, ColumnScanLabel::kGround);
  std::vector<float> confidences(3, 1.0F);
  EXPECT_FALSE(scan.segment(labels, confidences));  // no input
  auto row = pcl::make_shared<Cloud>();
  for (int k = 0; k < 10; ++k) row->push_back(at(distanceOf(k), 0.0F));  // height 1
  scan.setInputCloud(row);
  labels.assign(3, ColumnScanLabel::kGround);
  EXPECT_FALSE(scan.segment(labels, confidences));
  EXPECT_TRUE(labels.empty());
  EXPECT_TRUE(confidences.empty());

  scan.setInputCloud(organized({flat(10)}));
  ColumnScanParameters bad;
  bad.max_incline = -5.0;
  scan.setParameters(bad);
  EXPECT_FALSE(scan.segment(labels, confidences));
  EXPECT_TRUE(labels.empty());
  scan.setParameters({});
  EXPECT_TRUE(scan.segment(labels, confidences));
  EXPECT_EQ(labels.size(), 10U);
}

TEST(ColumnScan, DeterministicAndNothingLeaksBetweenFrames) {
  const auto step = organized({column(60, [](int k) { return k < 30 ? 0.0F : 0.2F; }), flat(60)});
  const auto other = organized({column(30, [](int) { return -0.5F; }), flat(30), flat(30)});
  ColumnScanSegmentation<pcl::PointXYZL> scan;
  scan.setParameters(builtColumnParameters());
  std::vector<ColumnScanLabel> first, again, between;
  std::vector<float> first_c, again_c, between_c;
  scan.setInputCloud(step);
  ASSERT_TRUE(scan.segment(first, first_c));
  scan.setInputCloud(other);
  ASSERT_TRUE(scan.segment(between, between_c));
  scan.setInputCloud(step);
  ASSERT_TRUE(scan.segment(again, again_c));
  EXPECT_EQ(first, again);
  EXPECT_EQ(first_c, again_c);
  const Result fresh = run(step);
  EXPECT_EQ(first, fresh.labels);
  EXPECT_EQ(first_c, fresh.confidences);
  EXPECT_EQ(between, run(other).labels);
  // The step is really there, so the comparison compares something.
  EXPECT_EQ(code(first[pixelOf(*step, 0, 40)]), 'O');
  EXPECT_EQ(code(first[pixelOf(*step, 1, 40)]), 'G');
}

TEST(ColumnScan, RealKinectFrameLearn0) {
  // mOSD learn0 (Kinect 640x480, 0.61 m above a table, labelled: 1-9 table, >= 20 objects)
  // in base_link with its calibrated mount, Table 2 parameters as the paper ran it (the
  // package's 0.4 m minimum distance, which Table 2 does not set).
  const std::string data = std::string(PCL_GREENSEG_TEST_DATA_DIR) + "/mosd";
  PCDCloud file;
  Cloud camera;
  std::string error;
  ASSERT_TRUE(loadPCD(data + "/learn0.pcd", file, error)) << error;
  ASSERT_TRUE(toXYZL(file.blob, camera, error)) << error;
  std::vector<std::uint32_t> truth;
  ASSERT_TRUE(readLabelField(file.blob, "label", truth, error)) << error;
  std::map<std::string, Extrinsics> table;
  ASSERT_TRUE(loadExtrinsicsTable(data + "/extrinsics_calibrated.txt", table, error)) << error;
  auto cloud = pcl::make_shared<Cloud>();
  pcl::transformPointCloud(camera, *cloud, table.at("learn0.pcd").cast<float>().matrix());
  ASSERT_EQ(cloud->height, 480U);

  const Result result = run(cloud, ColumnScanParameters::fromTable2(GreenSegParameters{}));
  std::size_t table_points = 0, table_ground = 0, table_elevated = 0;
  std::size_t object_points = 0, object_ground = 0, object_off_ground = 0;
  std::size_t nan_points = 0, undefined = 0;
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const ColumnScanLabel label = result.labels[i];
    undefined += label == ColumnScanLabel::kUndefined ? 1 : 0;
    if (!pcl::isFinite((*cloud)[i])) ++nan_points;
    if (truth[i] >= 1 && truth[i] <= 9) {
      ++table_points;
      table_ground += label == ColumnScanLabel::kGround ? 1 : 0;
      table_elevated += label == ColumnScanLabel::kElevated ? 1 : 0;
    } else if (truth[i] >= 20) {
      ++object_points;
      object_ground += label == ColumnScanLabel::kGround ? 1 : 0;
      object_off_ground +=
          label == ColumnScanLabel::kObstacle || label == ColumnScanLabel::kElevated ? 1 : 0;
    }
  }
  // Measured at this commit: table 129,691 of 153,323 ground (0.846), 12,479 elevated, the
  // rest nearer than the package's 0.4 m (invalid); objects 2 of 28,969 ground, 28,967
  // obstacle or elevated. Thresholds sit a margin from those numbers.
  EXPECT_EQ(undefined, nan_points);  // every NaN, row 0 too, and nothing else
  ASSERT_GT(table_points, 100000U);
  ASSERT_GT(object_points, 20000U);
  EXPECT_GT(static_cast<double>(table_ground) / table_points, 0.82);
  EXPECT_LT(static_cast<double>(object_ground) / object_points, 0.001);
  EXPECT_GT(static_cast<double>(object_off_ground) / object_points, 0.999);
  // The column logic's price: behind an object the rest of the column is off the ground, so
  // the table in its image shadow is "elevated".
  EXPECT_GT(static_cast<double>(table_elevated) / table_points, 0.05);
}

}  // namespace
}  // namespace pcl_greenseg::test
