#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <pcl/conversions.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <nlohmann/json.hpp>

#include "pcl_greenseg/evaluation/evaluation.h"
#include "pcl_greenseg/evaluation/evaluation_report.h"

using pcl_greenseg::ClassMetrics;
using pcl_greenseg::ConfusionMatrix;
using pcl_greenseg::Label;
using pcl_greenseg::LabelScheme;
using pcl_greenseg::TruthMap;

namespace {

constexpr std::uint32_t U = 0, G = 1, O = 2, A = 3, N = 4;  // greenseg numbering

TruthMap greensegTruth() { return *pcl_greenseg::truthMapFromString("greenseg"); }

ConfusionMatrix evaluate(const std::vector<std::uint32_t>& truth,
                         const std::vector<std::uint32_t>& predicted,
                         const TruthMap& map = greensegTruth(),
                         LabelScheme scheme = LabelScheme::kGreenSeg) {
  ConfusionMatrix m;
  std::string error;
  EXPECT_TRUE(pcl_greenseg::evaluateLabels(truth, predicted, map, scheme, m, error)) << error;
  return m;
}

// Ten points: 3 ground all right; 4 obstacles, one called ground; 2 above, one called
// obstacle; one point without truth (called above) that must not count anywhere.
const std::vector<std::uint32_t> kTruth = {G, G, G, O, O, O, O, A, A, U};
const std::vector<std::uint32_t> kPred = {G, G, G, G, O, O, O, A, O, A};

pcl::PCLPointCloud2 labelledCloud(const std::vector<std::uint32_t>& labels) {
  pcl::PointCloud<pcl::PointXYZL> cloud;
  for (std::uint32_t l : labels) {
    pcl::PointXYZL p;
    p.x = p.y = p.z = 1.0F;
    p.label = l;
    cloud.push_back(p);
  }
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  return blob;
}

// A cloud whose only field is `name` with the given type, one value per point.
template <typename T>
pcl::PCLPointCloud2 scalarCloud(const std::string& name, std::uint8_t datatype,
                                const std::vector<T>& values) {
  pcl::PCLPointCloud2 blob;
  pcl::PCLPointField field;
  field.name = name;
  field.offset = 0;
  field.datatype = datatype;
  field.count = 1;
  blob.fields.push_back(field);
  blob.point_step = sizeof(T);
  blob.width = static_cast<std::uint32_t>(values.size());
  blob.height = 1;
  blob.row_step = blob.point_step * blob.width;
  blob.data.resize(values.size() * sizeof(T));
  std::memcpy(blob.data.data(), values.data(), blob.data.size());
  return blob;
}

}  // namespace

TEST(ConfusionMatrix, HandComputedScores) {
  const ConfusionMatrix m = evaluate(kTruth, kPred);
  EXPECT_EQ(m.total(), 9U);
  EXPECT_EQ(m.ignored(), 1U);
  EXPECT_EQ(m.count(Label::kObstacle, Label::kGround), 1U);

  const ClassMetrics g = m.metrics(Label::kGround);
  EXPECT_EQ(g.tp, 3U);
  EXPECT_EQ(g.fp, 1U);
  EXPECT_EQ(g.fn, 0U);
  EXPECT_EQ(g.support, 3U);
  EXPECT_DOUBLE_EQ(g.precision, 0.75);
  EXPECT_DOUBLE_EQ(g.recall, 1.0);
  EXPECT_DOUBLE_EQ(g.f1, 6.0 / 7.0);
  EXPECT_DOUBLE_EQ(g.iou, 0.75);

  const ClassMetrics o = m.metrics(Label::kObstacle);
  EXPECT_EQ(o.tp, 3U);
  EXPECT_EQ(o.fp, 1U);
  EXPECT_EQ(o.fn, 1U);
  EXPECT_DOUBLE_EQ(o.precision, 0.75);
  EXPECT_DOUBLE_EQ(o.recall, 0.75);
  EXPECT_DOUBLE_EQ(o.f1, 0.75);
  EXPECT_DOUBLE_EQ(o.iou, 0.6);

  const ClassMetrics a = m.metrics(Label::kAbove);
  EXPECT_EQ(a.tp, 1U);
  EXPECT_EQ(a.fp, 0U);  // the ignored point predicted above is no false positive
  EXPECT_EQ(a.fn, 1U);
  EXPECT_DOUBLE_EQ(a.precision, 1.0);
  EXPECT_DOUBLE_EQ(a.recall, 0.5);
  EXPECT_DOUBLE_EQ(a.f1, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(a.iou, 0.5);

  EXPECT_DOUBLE_EQ(m.missedObstacleRate(), 0.25);
}

TEST(ConfusionMatrix, UndefinedScoresAreNaN) {
  const ClassMetrics n = evaluate(kTruth, kPred).metrics(Label::kNoise);
  EXPECT_EQ(n.support, 0U);
  EXPECT_TRUE(std::isnan(n.precision));
  EXPECT_TRUE(std::isnan(n.recall));
  EXPECT_TRUE(std::isnan(n.f1));
  EXPECT_TRUE(std::isnan(n.iou));

  const ConfusionMatrix empty;
  EXPECT_TRUE(std::isnan(empty.missedObstacleRate()));
  EXPECT_TRUE(std::isnan(empty.mean().precision));
  EXPECT_TRUE(std::isnan(empty.mean().iou));
  EXPECT_TRUE(empty.supportedClasses().empty());
}

TEST(ConfusionMatrix, MeanOverSupportedClassesOnly) {
  const ConfusionMatrix m = evaluate(kTruth, kPred);
  EXPECT_EQ(m.supportedClasses(),
            (std::vector<Label>{Label::kGround, Label::kObstacle, Label::kAbove}));
  const ClassMetrics mean = m.mean();
  EXPECT_DOUBLE_EQ(mean.precision, (0.75 + 0.75 + 1.0) / 3.0);
  EXPECT_DOUBLE_EQ(mean.recall, 0.75);
  EXPECT_DOUBLE_EQ(mean.f1, (6.0 / 7.0 + 0.75 + 2.0 / 3.0) / 3.0);
  EXPECT_DOUBLE_EQ(mean.iou, (0.75 + 0.6 + 0.5) / 3.0);
  EXPECT_EQ(mean.tp, 7U);
  EXPECT_EQ(mean.support, 9U);
}

TEST(ConfusionMatrix, NeverPredictedSupportedClassCountsZeroPrecisionInMean) {
  // Noise has truth but is never predicted: its precision is 0/0, and skipping it in the
  // mean would reward a method for ignoring the class.
  const ConfusionMatrix m = evaluate({G, G, N, N}, {G, G, U, G});
  const ClassMetrics n = m.metrics(Label::kNoise);
  EXPECT_TRUE(std::isnan(n.precision));
  EXPECT_DOUBLE_EQ(n.recall, 0.0);
  EXPECT_DOUBLE_EQ(n.iou, 0.0);
  EXPECT_EQ(n.fn, 2U);  // predicted unknown is a miss too
  const ClassMetrics g = m.metrics(Label::kGround);
  EXPECT_DOUBLE_EQ(g.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.mean().precision, (2.0 / 3.0 + 0.0) / 2.0);
  EXPECT_DOUBLE_EQ(m.mean().recall, 0.5);
}

TEST(ConfusionMatrix, PredictedUnknownIsOnlyAFalseNegative) {
  const ConfusionMatrix m = evaluate({G, O}, {U, U});
  for (Label k : pcl_greenseg::kEvaluatedClasses) {
    EXPECT_EQ(m.metrics(k).fp, 0U);
  }
  EXPECT_EQ(m.metrics(Label::kGround).fn, 1U);
  EXPECT_EQ(m.metrics(Label::kObstacle).fn, 1U);
  EXPECT_DOUBLE_EQ(m.missedObstacleRate(), 0.0);
}

TEST(ConfusionMatrix, UnknownIsNoClass) {
  EXPECT_THROW(ConfusionMatrix().metrics(Label::kUnknown), std::invalid_argument);
}

TEST(ConfusionMatrix, MicroAveragingIsAddingMatrices) {
  const std::vector<std::uint32_t> t1 = {G, G, O, A, U, N}, p1 = {G, O, O, A, G, N};
  const std::vector<std::uint32_t> t2 = {O, O, G, N, A}, p2 = {G, O, G, U, O};
  std::vector<std::uint32_t> t = t1, p = p1;
  t.insert(t.end(), t2.begin(), t2.end());
  p.insert(p.end(), p2.begin(), p2.end());

  ConfusionMatrix sum = evaluate(t1, p1);
  sum += evaluate(t2, p2);
  const ConfusionMatrix whole = evaluate(t, p);
  EXPECT_EQ(sum, whole);
  EXPECT_EQ(sum.total(), 10U);
  EXPECT_EQ(sum.ignored(), 1U);
  EXPECT_DOUBLE_EQ(sum.metrics(Label::kObstacle).precision,
                   whole.metrics(Label::kObstacle).precision);
  EXPECT_DOUBLE_EQ(sum.missedObstacleRate(), 1.0 / 3.0);
}

TEST(TruthMap, Mosd) {
  const auto mosd = pcl_greenseg::truthMapFromString("mosd");
  ASSERT_TRUE(mosd.has_value());
  EXPECT_FALSE((*mosd)(0).has_value());
  EXPECT_EQ((*mosd)(1), Label::kGround);
  EXPECT_EQ((*mosd)(5), Label::kGround);
  EXPECT_EQ((*mosd)(9), Label::kGround);
  EXPECT_FALSE((*mosd)(10).has_value());
  EXPECT_FALSE((*mosd)(15).has_value());
  EXPECT_FALSE((*mosd)(19).has_value());
  EXPECT_EQ((*mosd)(20), Label::kObstacle);
  EXPECT_EQ((*mosd)(23), Label::kObstacle);
  EXPECT_EQ((*mosd)(47), Label::kObstacle);

  const ConfusionMatrix m = evaluate({0, 5, 15, 23, 23}, {G, G, O, O, G}, *mosd);
  EXPECT_EQ(m.total(), 3U);
  EXPECT_EQ(m.ignored(), 2U);
  EXPECT_DOUBLE_EQ(m.metrics(Label::kGround).precision, 0.5);
  EXPECT_DOUBLE_EQ(m.missedObstacleRate(), 0.5);
}

TEST(TruthMap, SchemePresets) {
  const auto reference = pcl_greenseg::truthMapFromString("reference");
  ASSERT_TRUE(reference.has_value());
  EXPECT_EQ((*reference)(0), Label::kGround);
  EXPECT_EQ((*reference)(3), Label::kNoise);
  EXPECT_FALSE((*reference)(255).has_value());
  const auto groundfloor = pcl_greenseg::truthMapFromString("groundfloor");
  ASSERT_TRUE(groundfloor.has_value());
  EXPECT_EQ((*groundfloor)(4), Label::kObstacle);
  EXPECT_FALSE((*groundfloor)(1).has_value());
  const auto greenseg = pcl_greenseg::truthMapFromString("greenseg");
  ASSERT_TRUE(greenseg.has_value());
  EXPECT_FALSE((*greenseg)(0).has_value());
  EXPECT_FALSE((*greenseg)(7).has_value());
  EXPECT_FALSE(pcl_greenseg::truthMapFromString("bogus").has_value());
}

TEST(EvaluateLabels, DecodesThePredictedScheme) {
  // reference numbering: 0 ground, 1 obstacle, 255 invalid
  const ConfusionMatrix m =
      evaluate({G, O, O}, {0, 1, 255}, greensegTruth(), LabelScheme::kReference);
  EXPECT_EQ(m.count(Label::kGround, Label::kGround), 1U);
  EXPECT_EQ(m.count(Label::kObstacle, Label::kObstacle), 1U);
  EXPECT_EQ(m.count(Label::kObstacle, Label::kUnknown), 1U);
}

TEST(EvaluateLabels, SizeMismatchFailsAndLeavesTheMatrix) {
  ConfusionMatrix m;
  m.add(Label::kGround, Label::kGround, 7);
  const ConfusionMatrix before = m;
  std::string error;
  EXPECT_FALSE(
      pcl_greenseg::evaluateLabels({G, G}, {G}, greensegTruth(), LabelScheme::kGreenSeg, m, error));
  EXPECT_NE(error.find("2"), std::string::npos);
  EXPECT_EQ(m, before);
}

TEST(ReadLabelField, PointXYZLLabels) {
  std::vector<std::uint32_t> labels;
  std::string error;
  ASSERT_TRUE(pcl_greenseg::readLabelField(labelledCloud(kTruth), "label", labels, error)) << error;
  EXPECT_EQ(labels, kTruth);
}

TEST(ReadLabelField, MissingFieldNamesIt) {
  std::vector<std::uint32_t> labels;
  std::string error;
  EXPECT_FALSE(pcl_greenseg::readLabelField(labelledCloud(kTruth), "gt", labels, error));
  EXPECT_NE(error.find("'gt'"), std::string::npos) << error;
  EXPECT_NE(error.find("label"), std::string::npos) << error;  // lists what is there
}

TEST(ReadLabelField, OtherScalarTypes) {
  std::vector<std::uint32_t> labels;
  std::string error;
  ASSERT_TRUE(pcl_greenseg::readLabelField(
      scalarCloud<float>("label", pcl::PCLPointField::FLOAT32, {0.0F, 2.0F, 23.0F}), "label",
      labels, error))
      << error;
  EXPECT_EQ(labels, (std::vector<std::uint32_t>{0, 2, 23}));
  ASSERT_TRUE(pcl_greenseg::readLabelField(
      scalarCloud<std::uint8_t>("label", pcl::PCLPointField::UINT8, {255, 1}), "label", labels,
      error));
  EXPECT_EQ(labels, (std::vector<std::uint32_t>{255, 1}));
  ASSERT_TRUE(pcl_greenseg::readLabelField(
      scalarCloud<std::int16_t>("label", pcl::PCLPointField::INT16, {3, 4}), "label", labels,
      error));
  EXPECT_EQ(labels, (std::vector<std::uint32_t>{3, 4}));
  ASSERT_TRUE(pcl_greenseg::readLabelField(
      scalarCloud<double>("label", pcl::PCLPointField::FLOAT64, {4.0}), "label", labels, error));
  EXPECT_EQ(labels, (std::vector<std::uint32_t>{4}));
}

TEST(ReadLabelField, RejectsValuesThatAreNoLabel) {
  std::vector<std::uint32_t> labels = {9};
  std::string error;
  EXPECT_FALSE(pcl_greenseg::readLabelField(
      scalarCloud<float>("label", pcl::PCLPointField::FLOAT32, {1.0F, 2.5F}), "label", labels,
      error));
  EXPECT_NE(error.find("point 1"), std::string::npos) << error;
  EXPECT_FALSE(
      pcl_greenseg::readLabelField(scalarCloud<float>("label", pcl::PCLPointField::FLOAT32,
                                                      {std::numeric_limits<float>::quiet_NaN()}),
                                   "label", labels, error));
  EXPECT_FALSE(pcl_greenseg::readLabelField(
      scalarCloud<std::int32_t>("label", pcl::PCLPointField::INT32, {-1}), "label", labels, error));
  EXPECT_FALSE(pcl_greenseg::readLabelField(
      scalarCloud<std::uint64_t>("label", pcl::PCLPointField::UINT64, {1ULL << 40}), "label",
      labels, error));
  EXPECT_EQ(labels, (std::vector<std::uint32_t>{9}));  // untouched on failure
}

TEST(ReadLabelField, RejectsInconsistentLayouts) {
  std::vector<std::uint32_t> labels;
  std::string error;

  pcl::PCLPointCloud2 vector_field = labelledCloud({G, G});
  for (auto& f : vector_field.fields)
    if (f.name == "label") f.count = 2;
  EXPECT_FALSE(pcl_greenseg::readLabelField(vector_field, "label", labels, error));
  EXPECT_NE(error.find("COUNT"), std::string::npos) << error;

  pcl::PCLPointCloud2 outside = labelledCloud({G, G});
  for (auto& f : outside.fields)
    if (f.name == "label") f.offset = outside.point_step - 2;
  EXPECT_FALSE(pcl_greenseg::readLabelField(outside, "label", labels, error));

  pcl::PCLPointCloud2 short_data = labelledCloud({G, G, G});
  short_data.data.resize(short_data.data.size() - 1);
  EXPECT_FALSE(pcl_greenseg::readLabelField(short_data, "label", labels, error));

  pcl::PCLPointCloud2 huge = labelledCloud({G, G});
  huge.width = 1;
  huge.height = 0xFFFFFFFFU;
  huge.row_step = 0xFFFFFFFFU;
  EXPECT_FALSE(pcl_greenseg::readLabelField(huge, "label", labels, error));
}

TEST(ReadLabelField, OrganizedRowsWithPadding) {
  // 2 x 2 uint32 labels with 4 padding bytes after each row.
  pcl::PCLPointCloud2 blob =
      scalarCloud<std::uint32_t>("label", pcl::PCLPointField::UINT32, {1, 2, 0, 3, 4, 0});
  blob.width = 2;
  blob.height = 2;
  blob.row_step = 12;
  std::vector<std::uint32_t> labels;
  std::string error;
  ASSERT_TRUE(pcl_greenseg::readLabelField(blob, "label", labels, error)) << error;
  EXPECT_EQ(labels, (std::vector<std::uint32_t>{1, 2, 3, 4}));
}

TEST(EvaluateClouds, ReportsWhichCloudFailed) {
  ConfusionMatrix m;
  std::string error;
  const auto map = greensegTruth();
  ASSERT_TRUE(pcl_greenseg::evaluateClouds(labelledCloud(kTruth), "label", map,
                                           labelledCloud(kPred), "label", LabelScheme::kGreenSeg, m,
                                           error))
      << error;
  EXPECT_EQ(m, evaluate(kTruth, kPred));

  EXPECT_FALSE(pcl_greenseg::evaluateClouds(labelledCloud(kTruth), "gt", map, labelledCloud(kPred),
                                            "label", LabelScheme::kGreenSeg, m, error));
  EXPECT_EQ(error.rfind("truth cloud:", 0), 0U) << error;
  EXPECT_FALSE(pcl_greenseg::evaluateClouds(labelledCloud(kTruth), "label", map,
                                            labelledCloud(kPred), "class", LabelScheme::kGreenSeg,
                                            m, error));
  EXPECT_EQ(error.rfind("predicted cloud:", 0), 0U) << error;
  EXPECT_FALSE(pcl_greenseg::evaluateClouds(labelledCloud(kTruth), "label", map,
                                            labelledCloud({G, G}), "label", LabelScheme::kGreenSeg,
                                            m, error));
  EXPECT_NE(error.find("10"), std::string::npos) << error;
}

TEST(EvaluationReport, Json) {
  const nlohmann::json j =
      nlohmann::json::parse(pcl_greenseg::formatJson(evaluate(kTruth, kPred), 1));
  EXPECT_DOUBLE_EQ(j["classes"]["ground"]["precision"].get<double>(), 0.75);
  EXPECT_EQ(j["classes"]["obstacle"]["fn"].get<int>(), 1);
  EXPECT_TRUE(j["classes"]["noise"]["precision"].is_null());
  EXPECT_EQ(j["mean"]["classes"], (nlohmann::json{"ground", "obstacle", "above"}));
  EXPECT_DOUBLE_EQ(j["mean"]["recall"].get<double>(), 0.75);
  EXPECT_EQ(j["confusion_matrix"]["labels"][2], "obstacle");
  EXPECT_EQ(j["confusion_matrix"]["rows"][2][1].get<int>(), 1);  // obstacle called ground
  EXPECT_EQ(j["confusion_matrix"]["rows"][0][3].get<int>(), 1);  // the ignored point
  EXPECT_DOUBLE_EQ(j["missed_obstacle_rate"].get<double>(), 0.25);
  EXPECT_EQ(j["points"].get<int>(), 9);
  EXPECT_EQ(j["ignored"].get<int>(), 1);
  EXPECT_EQ(j["frames"].get<int>(), 1);
  EXPECT_TRUE(
      nlohmann::json::parse(pcl_greenseg::formatJson(ConfusionMatrix(), 0))["missed_obstacle_rate"]
          .is_null());
}

TEST(EvaluationReport, Csv) {
  const ConfusionMatrix a = evaluate(kTruth, kPred), b = evaluate({G}, {O});
  ConfusionMatrix total = a;
  total += b;
  const std::string csv = pcl_greenseg::formatCsv({{"f,1.pcd", a}, {"f2.pcd", b}}, total);
  std::istringstream in(csv);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 1U + 3U * 5U);
  EXPECT_EQ(lines[0], "frame,class,tp,fp,fn,precision,recall,f1,iou,agreement");
  EXPECT_EQ(lines[1], "\"f,1.pcd\",ground,3,1,0,0.75,1,0.8571428571,0.75,0.7777777778");
  EXPECT_EQ(lines[4], "\"f,1.pcd\",noise,0,0,0,nan,nan,nan,nan,0.7777777778");
  EXPECT_EQ(lines[6], "f2.pcd,ground,0,0,1,nan,0,0,0,0");
  EXPECT_EQ(lines[11], "all,ground,3,1,1,0.75,0.75,0.75,0.6,0.7");  // 7 of 10 agree
  EXPECT_EQ(lines[15].rfind("all,mean,", 0), 0U);
}

TEST(EvaluationReport, AgreementIsTheDiagonalOverTheEvaluatedPoints) {
  // kTruth/kPred: 3 ground + 3 obstacle + 1 above on the diagonal, 9 points in D_GT.
  const ConfusionMatrix m = evaluate(kTruth, kPred);
  EXPECT_EQ(pcl_greenseg::agreeingPoints(m), 7U);
  EXPECT_DOUBLE_EQ(pcl_greenseg::labelAgreement(m), 7.0 / 9.0);
  // A truth point left unknown by the prediction disagrees; ignored truth never counts.
  const ConfusionMatrix unknown = evaluate({G, G, U}, {G, U, G});
  EXPECT_DOUBLE_EQ(pcl_greenseg::labelAgreement(unknown), 0.5);
  EXPECT_TRUE(std::isnan(pcl_greenseg::labelAgreement(ConfusionMatrix())));
  const nlohmann::json j = nlohmann::json::parse(pcl_greenseg::formatJson(m, 1));
  EXPECT_DOUBLE_EQ(j["agreement"].get<double>(), 7.0 / 9.0);
  EXPECT_EQ(j["agreeing_points"].get<int>(), 7);
  EXPECT_TRUE(
      nlohmann::json::parse(pcl_greenseg::formatJson(ConfusionMatrix(), 0))["agreement"].is_null());
  EXPECT_NE(pcl_greenseg::formatTable(m, 1).find(
                "agreement: 0.777778 (7 of 9 evaluated points in the same class)"),
            std::string::npos);
}

TEST(EvaluationReport, Table) {
  const std::string table = pcl_greenseg::formatTable(evaluate(kTruth, kPred), 1);
  EXPECT_NE(table.find("0.7500"), std::string::npos);
  EXPECT_NE(table.find("n/a"), std::string::npos);
  EXPECT_NE(table.find("ground, obstacle, above"), std::string::npos);
  EXPECT_NE(table.find("missed obstacle rate: 0.2500 (1 of 4"), std::string::npos) << table;
  EXPECT_NE(table.find("9 evaluated, 1 ignored, 1 frame"), std::string::npos) << table;
}

TEST(ConfusionMatrix, GroundBinaryMergesObstacleAboveAndNoise) {
  // kTruth/kPred plus a noise point called obstacle and an obstacle left unknown.
  const ConfusionMatrix m =
      evaluate({G, G, G, O, O, O, O, A, A, U, N, O}, {G, G, G, G, O, O, O, A, O, A, O, U});
  const pcl_greenseg::GroundBinaryMetrics b = m.groundBinary();
  EXPECT_EQ(b.ground.tp, 3U);
  EXPECT_EQ(b.ground.fp, 1U);
  EXPECT_EQ(b.ground.fn, 0U);
  EXPECT_EQ(b.ground.support, 3U);
  // Non-ground truth: 5 obstacles, 2 above, 1 noise = 8; in a non-ground class: O x3, A->A,
  // A->O, N->O = 6; the obstacle called ground and the one left unknown are misses.
  EXPECT_EQ(b.non_ground.support, 8U);
  EXPECT_EQ(b.non_ground.tp, 6U);
  EXPECT_EQ(b.non_ground.fn, 2U);
  EXPECT_EQ(b.non_ground.fp, 0U);  // no ground truth point was called non-ground
  EXPECT_DOUBLE_EQ(b.ground.iou, 0.75);
  EXPECT_DOUBLE_EQ(b.non_ground.iou, 0.75);
  EXPECT_DOUBLE_EQ(b.non_ground.precision, 1.0);
  EXPECT_DOUBLE_EQ(b.mean_iou, 0.75);
  EXPECT_DOUBLE_EQ(b.accuracy, 9.0 / 11.0);
  // The 4-class obstacle scores do not forgive noise called obstacle; the binary ones do.
  EXPECT_LT(m.metrics(Label::kObstacle).precision, b.non_ground.precision);
  EXPECT_TRUE(std::isnan(ConfusionMatrix().groundBinary().mean_iou));
}

TEST(EvaluationReport, RelativeImprovementIsTheRatioOfTheChange) {
  EXPECT_NEAR(pcl_greenseg::relativeImprovement(0.910, 0.925), 0.0165, 5e-5);  // paper Table 3
  EXPECT_NEAR(pcl_greenseg::relativeImprovement(0.847, 0.858), 0.0130, 5e-5);
  EXPECT_DOUBLE_EQ(pcl_greenseg::relativeImprovement(0.5, 0.25), -0.5);
  EXPECT_TRUE(std::isnan(pcl_greenseg::relativeImprovement(0.0, 0.5)));
  EXPECT_TRUE(
      std::isnan(pcl_greenseg::relativeImprovement(std::numeric_limits<double>::quiet_NaN(), 0.5)));
}

TEST(EvaluationReport, PaperTableLayout) {
  pcl_greenseg::MethodEvaluation base{"Base", evaluate({G, G, O, O}, {G, G, G, O}), {}, 1.0};
  pcl_greenseg::MethodEvaluation ours{"Ours", evaluate({G, G, O, O}, {G, G, O, O}), {}, 2.0};
  const std::string table = pcl_greenseg::formatPaperTable(base, ours);
  // Base: ground P 2/3, R 1, F1 0.8, IoU 2/3; obstacle P 1, R 0.5, F1 2/3, IoU 0.5.
  EXPECT_NE(table.find("| *ground* | 0.667 | **1.000** | 1.000 | 1.000 | 0.800 | **1.000** | "
                       "0.667 | **1.000** |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| *obstacle* | 1.000 | 1.000 | 0.500 | **1.000** |"), std::string::npos)
      << table;
  // Mean: P (2/3 + 1) / 2 = 0.833, R 0.75, F1 (0.8 + 2/3) / 2 = 0.733, IoU 0.583;
  // Improvement relative: P +20.00 %, R +33.33 %, F1 +36.36 %, IoU +71.43 %.
  EXPECT_NE(table.find("| **Mean** | 0.833 | **1.000** | 0.750 | **1.000** | 0.733 | **1.000** | "
                       "0.583 | **1.000** |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| **Improvement** | | +20.00 % | | +33.33 % | | +36.36 % | | +71.43 % |"),
            std::string::npos)
      << table;
  EXPECT_EQ(table.find("*above*"), std::string::npos);  // no truth support: no row
  EXPECT_NE(table.find("no truth points of above, noise"), std::string::npos) << table;
}

TEST(EvaluationReport, MethodTableAndComparisonCsv) {
  pcl_greenseg::MethodEvaluation a{"a", evaluate({G, O}, {G, G}), {}, 12.345};
  a.frames.push_back({"f.pcd", a.total});
  pcl_greenseg::MethodEvaluation b{
      "b", evaluate({G, O}, {G, O}), {}, std::numeric_limits<double>::quiet_NaN()};
  b.frames.push_back({"f.pcd", b.total});
  const std::string table = pcl_greenseg::formatMethodTable({a, b});
  // a: ground P 0.5 R 1 IoU 0.5; obstacle never predicted; missed 1 of 1 obstacle.
  EXPECT_NE(table.find("| a | 0.500 | 1.000 | 0.500 | - | 0.000 | 0.000 |"), std::string::npos)
      << table;
  EXPECT_NE(table.find("| 100.0 % | 12.3 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| b | 1.000 | 1.000 | 1.000 | 1.000 | 1.000 | 1.000 |"), std::string::npos)
      << table;
  EXPECT_NE(table.find("| 0.0 % | - |"), std::string::npos) << table;
  const std::string csv = pcl_greenseg::formatComparisonCsv({a, b});
  std::istringstream in(csv);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 1U + 2U * 2U * 5U);
  EXPECT_EQ(lines[0], "method,frame,class,tp,fp,fn,precision,recall,f1,iou,agreement");
  EXPECT_EQ(lines[1], "a,f.pcd,ground,1,1,0,0.5,1,0.6666666667,0.5,0.5");
  EXPECT_EQ(lines[11].rfind("b,f.pcd,ground,1,0,0,", 0), 0U) << lines[11];
}
