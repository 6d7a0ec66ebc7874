// The paper's baseline, Intel's column scan (shared/reference/baseline_column_scan.md), on
// hand-built image columns whose answer follows from the cascade, and once on a real frame.
// A column is written bottom row first: pixel k sits in image row height - 1 - k, at
// horizontal distance d = 0.21 + 0.02 k unless said otherwise (k 0-4 are nearer than
// d_min = 0.3 m). Expected labels are one character per pixel, bottom first:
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

Result run(const Cloud::Ptr& cloud, const ColumnScanParameters& parameters = {},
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
  // 30 degrees (0.05 / 0.08); its 10-pixel sample is all steep and the face passes 12 cm
  // within the look-ahead (0.12 / tan 30 = 0.208 m): the column leaves the ground there.
  // k 26-29 sit on the floor height: off the ground with confidence 0 (unknown). Face
  // pixels in the band get |h| / 0.12 (elevated), above it obstacle, and so does the top;
  // the floor behind is in the band again but the column stays off the ground.
  EXPECT_EQ(columnCodes(*cloud, result, 0),
            "IIIII" + rep('G', 21) + "0000" + "EEEE" + "OOOO" + rep('O', 10) + rep('E', 11) + "I");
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
  // look-ahead the ramp rises past 12 cm: off the ground at k 19. k 19-20 lie at the floor
  // height (unknown), the ramp below 10.8 cm is elevated, above it obstacle.
  EXPECT_EQ(columnCodes(*cloud, result, 1),
            "IIIII" + rep('G', 14) + "00" + "EEEEE" + rep('O', 23) + "I");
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
  // k 22 (d 0.65) is steep against the face (0.06 / 0.06) with 3 steep of 10 above it; its
  // look-ahead ends at 0.65 + 0.208 = 0.858, short of the obstacle at 1.01: nothing there
  // leaves the band, so the step is ground (the plateau becomes the floor). k 35 is steep
  // against the obstacle and sees it 0.2 m above the plateau: off the ground there.
  EXPECT_EQ(columnCodes(*cloud, result, 0), "IIIII" + rep('G', 30) + "00000" + rep('O', 19) + "I");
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
  // k 16: four of its ten samples are steep, and the look-ahead meets the -0.15 m pixels.
  EXPECT_EQ(columnCodes(*cloud, result, 0), "IIIII" + rep('G', 11) + "00000" + rep('O', 18) + "I");
}

TEST(ColumnScan, CliffFloorFarBelowTheRobotIsNotGround) {
  // Column 0: the visible floor is 0.5 m below base_link: the first band pixel's slope from
  // the origin is -0.5 / 0.31 < -tan 30, and so are its samples (d < 0.866); the look-ahead
  // sees 0.5 m below the floor: every pixel is off the ground, 0.5 / 0.12 -> obstacle.
  // Column 1: 0.1 m below (slope -0.32): ground.
  const auto cloud =
      organized({column(30, [](int) { return -0.5F; }), column(30, [](int) { return -0.1F; })});
  const Result result = run(cloud);
  EXPECT_EQ(columnCodes(*cloud, result, 0), "IIIII" + rep('O', 24) + "I");
  EXPECT_EQ(columnCodes(*cloud, result, 1), "IIIII" + rep('G', 24) + "I");
}

TEST(ColumnScan, CliffIsJudgedOnlyOnTheFirstSurfacePixel) {
  // The original's limitation: once ground is seen, a drop of 0.5 m at d 0.6 is a negative
  // incline and the lower floor becomes ground.
  const auto cloud = organized({column(30, [](int k) { return k < 20 ? 0.0F : -0.5F; })});
  const Result result = run(cloud);
  EXPECT_EQ(columnCodes(*cloud, result, 0), "IIIII" + rep('G', 24) + "I");
}

TEST(ColumnScan, OutlierPixelsStayGroundUntilThreeOfTenAreSteep) {
  // Ghost pixels 0.2 m below a flat floor (multipath) at k 20, 22, 24, 26. Each ghost is
  // steep against the floor 5 rows up; the look-ahead from k 20 would see the ghost at k 22
  // more than 12 cm under the last ground, so only the outlier test keeps columns 1 and 2
  // on the ground.
  const auto withGhosts = [](const std::vector<int>& ghosts) {
    Column c = flat(40);
    for (int k : ghosts) c[k].z = -0.2F;
    return c;
  };
  const auto cloud = organized({withGhosts({20}), withGhosts({20, 22}), withGhosts({20, 22, 24}),
                                withGhosts({20, 22, 24, 26})});
  const Result result = run(cloud);
  const std::string all_ground = "IIIII" + rep('G', 34) + "I";
  EXPECT_EQ(columnCodes(*cloud, result, 0), all_ground);
  EXPECT_EQ(columnCodes(*cloud, result, 1), all_ground);
  EXPECT_EQ(columnCodes(*cloud, result, 2), all_ground);  // 2 of 10 steep: still an outlier
  // 3 of 10: the column leaves the ground at k 20; ghosts are 0.2 / 0.12 -> obstacle, the
  // floor between and behind them unknown.
  EXPECT_EQ(columnCodes(*cloud, result, 3),
            "IIIII" + rep('G', 15) + "O0O0O0O" + rep('0', 12) + "I");
}

TEST(ColumnScan, AboveRobotHeightFadesToTheCeiling) {
  // Floor to k 29 (d 0.79), then points from 3 m away at rising heights. Between
  // robot_height 0.5 and the 3 m ceiling the confidence is (3 - h) / 2.5: > 0.9 obstacle,
  // else elevated; over 3 m above; 150 m is outside (-10, 100): invalid. The floor stays
  // ground: the steep floor pixels k 28-29 find nothing within the look-ahead.
  const std::vector<float> heights = {0.6F, 0.7F, 0.8F, 1.5F, 2.5F, 2.95F, 3.05F, 10.0F, 150.0F};
  Column c = flat(40);
  for (int i = 0; i < 9; ++i) c[30 + i] = at(3.0F + 0.02F * static_cast<float>(i), heights[i]);
  const auto cloud = organized({c});
  const Result result = run(cloud);
  EXPECT_EQ(columnCodes(*cloud, result, 0), "IIIII" + rep('G', 25) + "OOEEEEAA" + "II");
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
  EXPECT_EQ(p.min_distance_to_ego, 0.45);
  EXPECT_EQ(p.max_incline, 12.0);
  EXPECT_EQ(p.robot_height, 1.1);
  const ColumnScanParameters table2 = ColumnScanParameters::fromTable2(GreenSegParameters{});
  EXPECT_EQ(table2.max_surface_height, 0.12);
  EXPECT_EQ(table2.min_distance_to_ego, 0.3);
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
  const Result masked = run(cloud, {}, indices);
  EXPECT_EQ(columnCodes(*cloud, masked, 0), "IIIII" + rep('G', 10) + "U" + rep('G', 13) + "I");
  // Row 0 stays invalid whether indexed or not.
  EXPECT_EQ(columnCodes(*cloud, masked, 1), "IIIIIGGUG" + rep('G', 20) + "I");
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
  // in base_link with its calibrated mount, Table 2 parameters as the paper ran it.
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
    if (i >= cloud->width && !pcl::isFinite((*cloud)[i])) ++nan_points;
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
  // Measured at this commit: table 140,648 of 153,323 ground (0.917), 12,675 elevated;
  // objects 1 of 28,969 ground, 20,761 obstacle + 8,207 elevated. No table point is nearer
  // than d_min. Thresholds sit a margin from those numbers.
  EXPECT_EQ(undefined, nan_points);  // every NaN outside row 0, nothing else
  ASSERT_GT(table_points, 100000U);
  ASSERT_GT(object_points, 20000U);
  EXPECT_GT(static_cast<double>(table_ground) / table_points, 0.90);
  EXPECT_LT(static_cast<double>(object_ground) / object_points, 0.001);
  EXPECT_GT(static_cast<double>(object_off_ground) / object_points, 0.999);
  // The column logic's price: behind an object the rest of the column is off the ground, so
  // the table in its image shadow is "elevated".
  EXPECT_GT(static_cast<double>(table_elevated) / table_points, 0.05);
}

}  // namespace
}  // namespace pcl_greenseg::test
