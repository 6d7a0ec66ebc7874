// DepthBandEvaluation on hand-built truth and prediction clouds: which band each point
// falls in, and which verification test took each lost ground point.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <pcl/conversions.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Geometry>

#include "pcl_greenseg/common/point_types.h"
#include "pcl_greenseg/evaluation/depth_band_evaluation.h"

namespace {

using pcl_greenseg::DepthBandEvaluation;
using pcl_greenseg::GreenSegParameters;
using pcl_greenseg::Label;
using pcl_greenseg::PointGreenSeg;

constexpr std::uint32_t G = 1, O = 2, N = 4;  // greenseg numbering
const float kNaN = std::numeric_limits<float>::quiet_NaN();

struct TruthPoint {
  float x, y, z;
  std::uint32_t label;
};

pcl::PCLPointCloud2 truthCloud(const std::vector<TruthPoint>& points) {
  pcl::PointCloud<pcl::PointXYZL> cloud;
  for (const TruthPoint& t : points) {
    pcl::PointXYZL p;
    p.x = t.x, p.y = t.y, p.z = t.z, p.label = t.label;
    cloud.push_back(p);
  }
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  return blob;
}

struct Predicted {
  std::uint32_t label;
  std::uint32_t neighbours;
  float rho, kappa;
};

pcl::PCLPointCloud2 predictedCloud(const std::vector<Predicted>& points) {
  pcl::PointCloud<PointGreenSeg> cloud;
  for (const Predicted& q : points) {
    PointGreenSeg p{};
    p.label = q.label, p.neighbours = q.neighbours, p.rho = q.rho, p.kappa = q.kappa;
    cloud.push_back(p);
  }
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  return blob;
}

const Eigen::Vector4f kOrigin = Eigen::Vector4f::Zero();
const Eigen::Quaternionf kIdentity = Eigen::Quaternionf::Identity();

bool add(DepthBandEvaluation& evaluation, const pcl::PCLPointCloud2& truth,
         const pcl::PCLPointCloud2& predicted, std::string& error,
         const Eigen::Vector4f& origin = kOrigin,
         const Eigen::Quaternionf& orientation = kIdentity) {
  const auto map = pcl_greenseg::truthMapFromString("greenseg");
  return evaluation.addFrame(truth, origin, orientation, "label", *map, predicted, "label",
                             pcl_greenseg::LabelScheme::kGreenSeg, error);
}

TEST(DepthBandEvaluation, BandsAndTheTestThatTookEachLostGroundPoint) {
  // Table 2: n_neighbors 30, rho_min 0.9, kappa_max 0.05. Optical frame: depth = z.
  const pcl::PCLPointCloud2 truth = truthCloud({
      {0.0F, 0.0F, 0.5F, G},   // band 0, kept
      {0.0F, 0.0F, 0.99F, G},  // band 0, too few neighbours
      {0.0F, 0.0F, 1.0F, G},   // band 1 (the edge belongs to the far band): rho too low
      {0.0F, 0.0F, 1.7F, O},   // band 1, an obstacle called ground
      {0.0F, 0.0F, 2.4F, G},   // band 2: kappa too high, became noise
      {0.0F, 0.0F, 2.6F, G},   // band 2: passed both tests, not reached
      {0.0F, 0.0F, 2.9F, G},   // band 2: |N| = 29, one short
      {kNaN, kNaN, kNaN, G},   // no depth: no band
  });
  const pcl::PCLPointCloud2 predicted = predictedCloud({
      {G, 40, 0.99F, 0.01F},
      {N, 10, kNaN, kNaN},
      {O, 40, 0.5F, 0.01F},
      {G, 40, 0.99F, 0.01F},
      {N, 40, 0.95F, 0.3F},
      {O, 40, 0.95F, 0.01F},
      {N, 29, 0.99F, 0.01F},
      {O, 40, 0.99F, 0.01F},
  });
  DepthBandEvaluation evaluation({1.0, 2.0}, GreenSegParameters());
  std::string error;
  ASSERT_TRUE(add(evaluation, truth, predicted, error)) << error;
  ASSERT_TRUE(evaluation.hasRejections());
  const auto& bands = evaluation.bands();
  ASSERT_EQ(bands.size(), 3U);
  EXPECT_EQ(bands[0].near, 0.0);
  EXPECT_EQ(bands[0].far, 1.0);
  EXPECT_EQ(bands[2].near, 2.0);
  EXPECT_TRUE(std::isinf(bands[2].far));

  EXPECT_EQ(bands[0].matrix.count(Label::kGround, Label::kGround), 1U);
  EXPECT_EQ(bands[0].matrix.count(Label::kGround, Label::kNoise), 1U);
  EXPECT_EQ(bands[0].matrix.total(), 2U);
  EXPECT_EQ(bands[1].matrix.count(Label::kGround, Label::kObstacle), 1U);
  EXPECT_EQ(bands[1].matrix.count(Label::kObstacle, Label::kGround), 1U);
  EXPECT_EQ(bands[1].matrix.total(), 2U);
  EXPECT_EQ(bands[2].matrix.count(Label::kGround, Label::kNoise), 2U);
  EXPECT_EQ(bands[2].matrix.count(Label::kGround, Label::kObstacle), 1U);
  EXPECT_EQ(bands[2].matrix.total(), 3U);

  EXPECT_EQ(bands[0].rejected.few_neighbours, 1U);
  EXPECT_EQ(bands[0].rejected.total(), 1U);
  EXPECT_EQ(bands[1].rejected.normal, 1U);
  EXPECT_EQ(bands[1].rejected.total(), 1U);  // the obstacle called ground is no lost ground
  EXPECT_EQ(bands[2].rejected.curvature, 1U);
  EXPECT_EQ(bands[2].rejected.not_reached, 1U);
  EXPECT_EQ(bands[2].rejected.few_neighbours, 1U);
  EXPECT_EQ(bands[2].rejected.total(), 3U);

  const std::string table = evaluation.format();
  EXPECT_NE(table.find("| 0.00 - 1.00 | 2 | 0 | 0.500 | 0.500 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| 2.00 - | 3 | 0 | 0.000 | 0.000 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| 33.3 % | 0.0 % | 33.3 % | 33.3 % |"), std::string::npos) << table;
}

TEST(DepthBandEvaluation, DepthIsAlongTheTruthCamerasOpticalAxis) {
  // A base_link truth cloud recording the paper's camera pose without tilt: optical z is
  // base_link x, so the depth is x - 0.4 whatever y and z are.
  Eigen::Matrix3f optical_to_base;
  optical_to_base << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Quaternionf orientation(optical_to_base);
  const Eigen::Vector4f origin(0.4F, 0.0F, 0.5F, 0.0F);
  const pcl::PCLPointCloud2 truth =
      truthCloud({{1.3F, 2.0F, -3.0F, G}, {1.5F, 0.0F, 0.0F, G}, {0.3F, 0.0F, 0.5F, G}});
  const pcl::PCLPointCloud2 predicted =
      predictedCloud({{G, 40, 1.0F, 0.0F}, {G, 40, 1.0F, 0.0F}, {G, 40, 1.0F, 0.0F}});
  DepthBandEvaluation evaluation({1.0}, GreenSegParameters());
  std::string error;
  ASSERT_TRUE(add(evaluation, truth, predicted, error, origin, orientation)) << error;
  // Depths 0.9, 1.1 and -0.1 (behind the camera: still the first band, [0, 1) by rule
  // "below the first edge").
  EXPECT_EQ(evaluation.bands()[0].matrix.total(), 2U);
  EXPECT_EQ(evaluation.bands()[1].matrix.total(), 1U);
}

TEST(DepthBandEvaluation, WithoutVerificationFieldsThereIsNoRejectionSplit) {
  const pcl::PCLPointCloud2 truth = truthCloud({{0.0F, 0.0F, 1.5F, G}});
  pcl::PointCloud<pcl::PointXYZL> plain;
  pcl::PointXYZL p;
  p.x = p.y = p.z = 0.0F;
  p.label = O;
  plain.push_back(p);
  pcl::PCLPointCloud2 predicted;
  pcl::toPCLPointCloud2(plain, predicted);
  DepthBandEvaluation evaluation({1.0}, GreenSegParameters());
  std::string error;
  ASSERT_TRUE(add(evaluation, truth, predicted, error)) << error;
  EXPECT_FALSE(evaluation.hasRejections());
  EXPECT_EQ(evaluation.bands()[1].matrix.count(Label::kGround, Label::kObstacle), 1U);
  EXPECT_EQ(evaluation.bands()[1].rejected.total(), 0U);
  EXPECT_EQ(evaluation.format().find("ground lost"), std::string::npos);
}

TEST(DepthBandEvaluation, ThresholdsAreTheGivenParameters) {
  const pcl::PCLPointCloud2 truth = truthCloud({{0.0F, 0.0F, 0.5F, G}});
  const pcl::PCLPointCloud2 predicted = predictedCloud({{N, 20, 0.95F, 0.01F}});
  GreenSegParameters thresholds;
  thresholds.n_neighbors = 10;  // 20 neighbours are enough now: rho 0.95 < 0.96 took it
  thresholds.rho_min = 0.96;
  DepthBandEvaluation evaluation({1.0}, thresholds);
  std::string error;
  ASSERT_TRUE(add(evaluation, truth, predicted, error)) << error;
  EXPECT_EQ(evaluation.bands()[0].rejected.normal, 1U);
  EXPECT_EQ(evaluation.bands()[0].rejected.total(), 1U);
}

TEST(DepthBandEvaluation, MismatchAndMissingFieldsFailAndAddNothing) {
  DepthBandEvaluation evaluation({1.0}, GreenSegParameters());
  std::string error;
  EXPECT_FALSE(add(evaluation, truthCloud({{0.0F, 0.0F, 0.5F, G}}),
                   predictedCloud({{G, 40, 1.0F, 0.0F}, {G, 40, 1.0F, 0.0F}}), error));
  EXPECT_EQ(error, "truth has 1 points, prediction 2");
  pcl::PCLPointCloud2 no_xyz = truthCloud({{0.0F, 0.0F, 0.5F, G}});
  for (auto& f : no_xyz.fields)
    if (f.name == "z") f.name = "depth";
  EXPECT_FALSE(add(evaluation, no_xyz, predictedCloud({{G, 40, 1.0F, 0.0F}}), error));
  EXPECT_EQ(error.rfind("truth cloud: no field 'z'", 0), 0U) << error;
  EXPECT_FALSE(evaluation.hasRejections());
  for (const auto& band : evaluation.bands()) EXPECT_EQ(band.matrix.total(), 0U);
}

TEST(DepthBandEvaluation, EdgesMustBePositiveFiniteAndAscending) {
  std::string error;
  EXPECT_TRUE(DepthBandEvaluation::validEdges({0.5, 1.0, 3.0}, error));
  EXPECT_FALSE(DepthBandEvaluation::validEdges({}, error));
  EXPECT_FALSE(DepthBandEvaluation::validEdges({1.0, 1.0}, error));
  EXPECT_FALSE(DepthBandEvaluation::validEdges({2.0, 1.0}, error));
  EXPECT_FALSE(DepthBandEvaluation::validEdges({0.0, 1.0}, error));
  EXPECT_FALSE(DepthBandEvaluation::validEdges({1.0, std::nan("")}, error));
  EXPECT_FALSE(DepthBandEvaluation::validEdges({1.0, HUGE_VAL}, error));
}

}  // namespace
