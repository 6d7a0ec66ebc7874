// End to end on real frames nobody here made: the labelled Kinect table-top scene learn0 of
// the mOSD data (bundled in data/mosd with its calibrated mount). Thresholds sit a margin
// below what the reference path measures (README, "Measured on real data").

#include <gtest/gtest.h>

#include <map>
#include <string>

#include "pcl_greenseg/evaluation.h"
#include "pcl_greenseg/extrinsics.h"
#include "pcl_greenseg/greenseg_pipeline.h"
#include "pcl_greenseg/pcd_io.h"

namespace pcl_greenseg::test {
namespace {

const std::string kData = std::string(PCL_GREENSEG_TEST_DATA_DIR) + "/mosd";

struct Frame {
  PCDCloud file;
  pcl::PointCloud<pcl::PointXYZL> cloud;
  Extrinsics extrinsics;
};

Frame loadFrame(const std::string& name) {
  Frame frame;
  std::string error;
  EXPECT_TRUE(loadPCD(kData + "/" + name, frame.file, error)) << error;
  EXPECT_TRUE(toXYZL(frame.file.blob, frame.cloud, error)) << error;
  std::map<std::string, Extrinsics> table;
  EXPECT_TRUE(loadExtrinsicsTable(kData + "/extrinsics_calibrated.txt", table, error)) << error;
  frame.extrinsics = table.at(name);
  return frame;
}

ConfusionMatrix score(const Frame& frame, const GreenSegResult& result) {
  std::vector<std::uint32_t> truth, predicted;
  std::string error;
  EXPECT_TRUE(readLabelField(frame.file.blob, "label", truth, error)) << error;
  for (const auto& p : *result.cloud) predicted.push_back(p.label);
  ConfusionMatrix matrix;
  EXPECT_TRUE(evaluateLabels(truth, predicted, *truthMapFromString("mosd"), LabelScheme::kGreenSeg,
                             matrix, error))
      << error;
  return matrix;
}

TEST(RealData, GreenSegOnMosdLearn0FindsTheTableAndMissesNoObject) {
  const Frame frame = loadFrame("learn0.pcd");
  ASSERT_EQ(frame.cloud.width, 640U);
  GreenSegPipeline base(GreenSegParameters(), Method::kBase);
  GreenSegPipeline greenseg(GreenSegParameters(), Method::kGreenSeg);
  base.setExtrinsics(frame.extrinsics.cast<float>());
  greenseg.setExtrinsics(frame.extrinsics.cast<float>());
  GreenSegResult base_result, result;
  base.compute(frame.cloud, base_result);
  greenseg.compute(frame.cloud, result);

  // Organized in, organized out; every point one label.
  EXPECT_EQ(result.cloud->width, 640U);
  EXPECT_EQ(result.cloud->height, 480U);
  ASSERT_TRUE(result.plane_found);
  EXPECT_LT(result.plane.inclineDegrees(), 2.0);  // the calibrated mount puts the table level

  const ConfusionMatrix base_scores = score(frame, base_result);
  const ConfusionMatrix scores = score(frame, result);
  EXPECT_GT(scores.metrics(Label::kGround).iou, 0.95);
  EXPECT_LT(scores.missedObstacleRate(), 0.01);
  EXPECT_GT(scores.metrics(Label::kObstacle).recall, 0.99);
  // The paper's claim: verification removes the object bases that the plane band calls ground.
  EXPECT_GT(base_scores.missedObstacleRate(), 0.2);
  EXPECT_GT(scores.mean().iou, base_scores.mean().iou);
}

}  // namespace
}  // namespace pcl_greenseg::test
