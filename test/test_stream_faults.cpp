// A bad frame in the middle of a stream changes nothing after it: one pipeline (buffers kept
// between frames, as a robot runs it) fed the two bundled mOSD frames, once clean and once
// with a fault between them. The frames after the fault must get the labels, bit for bit,
// of the clean stream.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"

namespace pcl_greenseg::test {
namespace {

const std::string kData = std::string(PCL_GREENSEG_TEST_DATA_DIR) + "/mosd";

struct Frame {
  pcl::PointCloud<pcl::PointXYZL> cloud;
  std::optional<Extrinsics> extrinsics;  ///< empty: the cloud is in base_link
};

Frame mosd(const std::string& name) {
  Frame frame;
  PCDCloud file;
  std::string error;
  EXPECT_TRUE(loadPCD(kData + "/" + name, file, error)) << error;
  EXPECT_TRUE(toXYZL(file.blob, frame.cloud, error)) << error;
  std::map<std::string, Extrinsics> table;
  EXPECT_TRUE(loadExtrinsicsTable(kData + "/extrinsics_calibrated.txt", table, error)) << error;
  frame.extrinsics = table.at(name);
  return frame;
}

std::vector<std::uint32_t> run(GreenSegPipeline& pipeline, const Frame& frame,
                               GreenSegResult& result) {
  if (frame.extrinsics)
    pipeline.setExtrinsics(frame.extrinsics->cast<float>());
  else
    pipeline.clearExtrinsics();
  pipeline.compute(frame.cloud, result);
  std::vector<std::uint32_t> labels;
  labels.reserve(result.cloud->size());
  for (const auto& p : *result.cloud) labels.push_back(p.label);
  return labels;
}

/// Every fault a stream meets, each as the frame itself.
std::map<std::string, Frame> faults(const Frame& table) {
  std::map<std::string, Frame> out;
  Frame nan = table;
  for (auto& p : nan.cloud) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  out["all NaN"] = nan;
  Frame empty;
  empty.extrinsics = table.extrinsics;
  out["empty"] = empty;
  Frame small;  // another size: every 4th pixel, still organized
  small.extrinsics = table.extrinsics;
  small.cloud.resize(160U, 120U);
  for (std::uint32_t v = 0; v < 120; ++v)
    for (std::uint32_t u = 0; u < 160; ++u) small.cloud.at(u, v) = table.cloud.at(4 * u, 4 * v);
  out["another size"] = small;
  Frame wall;  // base_link, a wall 2 m ahead: no plane within max_incline
  wall.cloud.resize(64U, 48U);
  for (std::uint32_t v = 0; v < 48; ++v)
    for (std::uint32_t u = 0; u < 64; ++u) {
      auto& p = wall.cloud.at(u, v);
      p.x = 2.0F;
      p.y = 1.0F - u / 32.0F;
      p.z = 1.5F - v / 36.0F;
    }
  out["no ground"] = wall;
  Frame jump = table;  // the mount jumps: the camera frame taken as base_link
  jump.extrinsics = Extrinsics::Identity();
  out["extrinsics jump"] = jump;
  return out;
}

TEST(StreamFaults, TheFramesAfterAFaultAreLabelledAsWithoutIt) {
  const std::vector<Frame> clean = {mosd("learn0.pcd"), mosd("learn33.pcd")};
  for (const bool field : {false, true}) {
    const GreenSegParameters parameters =
        field ? profileParameters(Profile::kField) : GreenSegParameters();
    GreenSegPipeline reference(parameters);
    GreenSegResult reference_result;
    std::vector<std::vector<std::uint32_t>> expected;
    for (const Frame& frame : clean) expected.push_back(run(reference, frame, reference_result));
    for (const auto& [name, fault] : faults(clean[0])) {
      GreenSegPipeline pipeline(parameters);
      GreenSegResult result;
      ASSERT_EQ(run(pipeline, clean[0], result), expected[0]);
      std::vector<std::uint32_t> faulty;
      ASSERT_NO_THROW(faulty = run(pipeline, fault, result)) << name;
      EXPECT_EQ(result.cloud->size(), fault.cloud.size()) << name;
      EXPECT_EQ(result.cloud->width, fault.cloud.width) << name;
      if (name == "all NaN" || name == "no ground" || name == "empty") {
        std::size_t ground = 0;
        for (const auto label : faulty) ground += label == toValue(Label::kGround);
        EXPECT_EQ(ground, 0U) << name;
      }
      EXPECT_EQ(run(pipeline, clean[1], result), expected[1]) << "after " << name;
      EXPECT_EQ(run(pipeline, clean[0], result), expected[0]) << "after " << name;
    }
  }
}

}  // namespace
}  // namespace pcl_greenseg::test
