// End to end on real frames nobody here made: the labelled Kinect table-top scenes learn0 and
// learn33 of the mOSD data (bundled in data/mosd with their calibrated mounts). Thresholds sit
// a margin below what the reference path measures (README, "Measured on real data").

#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <string>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/evaluation/evaluation.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"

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

/// One frame of a fresh pipeline with `parameters` on the frame's calibrated mount.
GreenSegResult segment(const Frame& frame, const GreenSegParameters& parameters) {
  GreenSegPipeline pipeline(parameters);
  pipeline.setExtrinsics(frame.extrinsics.cast<float>());
  GreenSegResult result;
  pipeline.compute(frame.cloud, result);
  return result;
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

TEST(RealData, FrameThreadsChangeNoBitOfTheOutput) {
  // Threads share a frame's points and tiles; a race or a share computed twice would
  // show as a different label, rho, kappa, count or exact-pass tally.
  const Frame frame = loadFrame("learn0.pcd");
  const auto run = [&frame](int frame_threads) {
    GreenSegParameters parameters;
    parameters.frame_threads = frame_threads;
    GreenSegPipeline pipeline(parameters);
    pipeline.setExtrinsics(frame.extrinsics.cast<float>());
    GreenSegResult result;
    pipeline.compute(frame.cloud, result);
    pipeline.compute(frame.cloud, result);  // the second frame reuses every buffer
    return result;
  };
  const GreenSegResult one = run(1);
  ASSERT_EQ(one.search, "organized");
  ASSERT_GT(one.exact_points, 0U);
  for (const int threads : {2, 3, 0}) {
    const GreenSegResult many = run(threads);
    EXPECT_EQ(many.exact_points, one.exact_points) << threads;
    EXPECT_EQ(many.region_points, one.region_points) << threads;
    ASSERT_EQ(many.cloud->size(), one.cloud->size());
    std::size_t differing = 0;
    for (std::size_t i = 0; i < one.cloud->size(); ++i) {
      const bool same_rho = std::memcmp(&many.rho[i], &one.rho[i], sizeof(float)) == 0;
      const bool same_kappa = std::memcmp(&(*many.normals)[i].curvature,
                                          &(*one.normals)[i].curvature, sizeof(float)) == 0;
      differing += (*many.cloud)[i].label != (*one.cloud)[i].label || !same_rho || !same_kappa ||
                           many.neighbours[i] != one.neighbours[i]
                       ? 1
                       : 0;
    }
    EXPECT_EQ(differing, 0U) << threads << " threads";
  }
}

TEST(RealData, DecimationTwoKeepsLearn0sScores) {
  // docs/decimation.md: on learn0 the lattice of every second pixel gives 99.83 % of the
  // exact labels and the same scores to within a few thousandths.
  const Frame frame = loadFrame("learn0.pcd");
  const auto run = [&frame](SearchMethod search, int decimation, int frame_threads) {
    GreenSegParameters parameters;
    parameters.search = search;
    parameters.decimation = decimation;
    parameters.frame_threads = frame_threads;
    return segment(frame, parameters);
  };
  const GreenSegResult exact = run(SearchMethod::kOrganized, 1, 1);
  const GreenSegResult decimated = run(SearchMethod::kBox, 2, 1);
  ASSERT_EQ(decimated.search, "box");
  EXPECT_EQ(decimated.cloud->width, 640U);
  EXPECT_EQ(decimated.cloud->height, 480U);
  std::size_t valid = 0, same = 0;
  for (std::size_t i = 0; i < exact.cloud->size(); ++i) {
    const auto reference = (*exact.cloud)[i].label;
    ASSERT_EQ(reference == 0, (*decimated.cloud)[i].label == 0) << i;  // the same P_valid
    if (reference == 0) continue;
    ++valid;
    same += (*decimated.cloud)[i].label == reference ? 1 : 0;
  }
  EXPECT_GE(static_cast<double>(same) / static_cast<double>(valid), 0.995);
  const ConfusionMatrix exact_scores = score(frame, exact);
  const ConfusionMatrix scores = score(frame, decimated);
  EXPECT_GT(scores.mean().iou, exact_scores.mean().iou - 0.005);
  EXPECT_LT(scores.missedObstacleRate(), exact_scores.missedObstacleRate() + 0.002);
  // The lattice's threads change nothing either.
  const GreenSegResult threaded = run(SearchMethod::kBox, 2, 2);
  for (std::size_t i = 0; i < exact.cloud->size(); ++i)
    ASSERT_EQ((*threaded.cloud)[i].label, (*decimated.cloud)[i].label) << i;
}

TEST(RealData, RoundsAfterTheRejectingOnesGiveLearn33sTableBack) {
  // -realtime's box_reject_passes 2 (docs/decimation.md, "-realtime"): on learn33 the
  // rounds after the second give back table that two rounds in all leave rejected, where
  // eight rounds both ways reject more of it.
  const Frame frame = loadFrame("learn33.pcd");
  const auto run = [&frame](int passes, int reject_passes) {
    GreenSegParameters parameters = realTimeParameters(GreenSegParameters());
    parameters.box_passes = passes;
    parameters.box_reject_passes = reject_passes;
    return segment(frame, parameters);
  };
  const GreenSegResult two = run(2, 2), realtime = run(8, 2), both_ways = run(8, 8);
  const auto ground = [](const GreenSegResult& result, std::size_t i) {
    return (*result.cloud)[i].label == toValue(Label::kGround);
  };
  std::size_t given_back = 0;
  for (std::size_t i = 0; i < two.cloud->size(); ++i) {
    ASSERT_TRUE(!ground(two, i) || ground(realtime, i)) << i;  // no ground is taken away
    given_back += ground(realtime, i) && !ground(two, i) ? 1 : 0;
  }
  EXPECT_GT(given_back, 100U);
  EXPECT_LT(both_ways.label_counts[toValue(Label::kGround)],
            realtime.label_counts[toValue(Label::kGround)]);
  EXPECT_GT(score(frame, realtime).mean().iou, score(frame, two).mean().iou);
  // As many rejecting rounds as rounds, or more: every round both ways, bit for bit.
  const GreenSegResult more = run(8, 64);
  for (std::size_t i = 0; i < more.cloud->size(); ++i)
    ASSERT_EQ((*more.cloud)[i].label, (*both_ways.cloud)[i].label) << i;
}

}  // namespace
}  // namespace pcl_greenseg::test
