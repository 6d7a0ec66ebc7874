// The organized fast path against the kd-tree reference path on real frames nobody here
// made (issue 4): per frame the two label clouds agree on >= 99.5 % of the valid points and
// their ground IoU is >= 0.995. scripts/exactness.sh measures every real frame of
// shared/data (docs/exactness.md); this test keeps four of them, one per sensor and scene
// kind, because each reference run costs ~10 s.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include <pcl/common/io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/evaluation/evaluation.h"
#include "pcl_greenseg/evaluation/evaluation_report.h"
#include "pcl_greenseg/io/depth_image_io.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/intrinsics_io.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "pcl_greenseg/io/realsense_depth_adapter.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"

namespace pcl_greenseg::test {
namespace {

const std::string kData = PCL_GREENSEG_TEST_DATA_DIR;
const std::string kConfig = kData + "/../config";

constexpr double kMinAgreement = 0.995;
constexpr double kMinGroundIou = 0.995;

/// A bundled real frame: a PCD with a mount table line, or a depth image with intrinsics
/// and a mount file. Depth images stay in the optical frame and the pipeline applies the
/// mount (Eq. 1), as pcl_greenseg -depth does.
struct FrameCase {
  std::string name;
  std::string input;       ///< .pcd or depth image, relative to data/
  std::string mount;       ///< extrinsics table (.txt, keyed by file name) or file, data/
  std::string intrinsics;  ///< config/ file for depth images, empty for PCDs
};

const FrameCase kFrames[] = {
    {"mosd_learn0", "mosd/learn0.pcd", "mosd/extrinsics_calibrated.txt", ""},
    {"pcl_floor", "pcl_floor/frame_20121214T142255.814212.pcd",
     "pcl_floor/extrinsics_estimated.txt", ""},
    {"tum_office", "rgbd/tum_office_depth.png", "rgbd/tum_office.extrinsics.yaml",
     "intrinsics_tum_fr1.json"},
    {"nyu_dining", "rgbd/nyu_dining_rawdepth.png", "rgbd/nyu_dining.extrinsics.yaml",
     "intrinsics_nyu_crop.json"},
};

// ctest names a parameterized test with its printed value: the frame's name, not bytes.
void PrintTo(const FrameCase& c, std::ostream* os) { *os << c.name; }

std::string baseName(const std::string& path) { return path.substr(path.find_last_of('/') + 1); }

/// A frame loaded with the library's readers, as the tools load it.
struct LoadedFrame {
  pcl::PointCloud<pcl::PointXYZ> cloud;  ///< organized, camera optical frame
  Extrinsics extrinsics;
};

LoadedFrame load(const FrameCase& c) {
  LoadedFrame frame;
  std::string error;
  const std::string input = kData + "/" + c.input, mount = kData + "/" + c.mount;
  if (c.intrinsics.empty()) {
    PCDCloud file;
    pcl::PointCloud<pcl::PointXYZL> xyzl;
    EXPECT_TRUE(loadPCD(input, file, error)) << error;
    EXPECT_TRUE(toXYZL(file.blob, xyzl, error)) << error;
    pcl::copyPointCloud(xyzl, frame.cloud);
    std::map<std::string, Extrinsics> table;
    EXPECT_TRUE(loadExtrinsicsTable(mount, table, error)) << error;
    EXPECT_EQ(table.count(baseName(c.input)), 1U) << c.mount;
    frame.extrinsics = table[baseName(c.input)];
  } else {
    DepthImage depth;
    CameraIntrinsics k;
    EXPECT_TRUE(loadDepthImage(input, depth, error)) << error;
    EXPECT_TRUE(loadIntrinsics(kConfig + "/" + c.intrinsics, depth.width, depth.height, k, error))
        << error;
    RealSenseDepthAdapter adapter(k);
    EXPECT_TRUE(adapter.convert(depth, frame.cloud, error)) << error;
    EXPECT_TRUE(loadExtrinsicsFile(mount, frame.extrinsics, error)) << error;
  }
  return frame;
}

GreenSegPipeline pipelineFor(SearchMethod search, const Extrinsics& extrinsics) {
  GreenSegParameters parameters;  // Table 2
  parameters.search = search;
  GreenSegPipeline pipeline(parameters);
  pipeline.setExtrinsics(extrinsics.cast<float>());
  return pipeline;
}

std::vector<std::uint32_t> labelsOf(const GreenSegResult& result) {
  std::vector<std::uint32_t> labels;
  labels.reserve(result.cloud->size());
  for (const auto& p : *result.cloud) labels.push_back(p.label);
  return labels;
}

/// The reference's labels as truth (greenseg map: its label-0 points, never processed, are
/// left out), the organized path's as prediction: what pcl_greenseg_eval organized.pcd
/// kdtree.pcd counts.
ConfusionMatrix compare(const GreenSegResult& organized, const GreenSegResult& reference) {
  ConfusionMatrix matrix;
  std::string error;
  EXPECT_TRUE(evaluateLabels(labelsOf(reference), labelsOf(organized),
                             *truthMapFromString("greenseg"), LabelScheme::kGreenSeg, matrix,
                             error))
      << error;
  return matrix;
}

class OrganizedExactness : public ::testing::TestWithParam<FrameCase> {};

TEST_P(OrganizedExactness, AgreesWithTheKdTreeReference) {
  const FrameCase& c = GetParam();
  const LoadedFrame frame = load(c);
  ASSERT_TRUE(frame.cloud.isOrganized()) << c.name;
  GreenSegResult organized, reference;
  pipelineFor(SearchMethod::kOrganized, frame.extrinsics).compute(frame.cloud, organized);
  pipelineFor(SearchMethod::kKdTree, frame.extrinsics).compute(frame.cloud, reference);

  EXPECT_EQ(organized.search, "organized");
  EXPECT_EQ(reference.search, "kdtree");
  // The fast path keeps the image grid: same width and height as the input.
  EXPECT_EQ(organized.cloud->width, frame.cloud.width);
  EXPECT_EQ(organized.cloud->height, frame.cloud.height);
  // Both paths share Eqs. 1-8, so the same points are valid and the same plane is found;
  // every frame here shows its floor or table.
  EXPECT_EQ(organized.valid_points, reference.valid_points);
  ASSERT_TRUE(reference.plane_found) << c.name;

  const ConfusionMatrix m = compare(organized, reference);
  EXPECT_EQ(m.total(), reference.valid_points);  // the agreement is over the valid points
  const double agreement = labelAgreement(m);
  const ClassMetrics ground = m.metrics(Label::kGround);
  ASSERT_GT(ground.support, 0U) << c.name;
  std::printf(
      "%s: %zu valid points, agreement %.4f %% (%llu disagree), ground IoU %.6f, "
      "exact_points %zu, organized %.0f ms, kd-tree %.0f ms\n",
      c.name.c_str(), reference.valid_points, 100.0 * agreement,
      static_cast<unsigned long long>(m.total() - agreeingPoints(m)), ground.iou,
      organized.exact_points, organized.total_ms, reference.total_ms);
  EXPECT_GE(agreement, kMinAgreement) << c.name;
  EXPECT_GE(ground.iou, kMinGroundIou) << c.name;
}

INSTANTIATE_TEST_SUITE_P(RealFrames, OrganizedExactness, ::testing::ValuesIn(kFrames),
                         [](const ::testing::TestParamInfo<FrameCase>& info) {
                           return info.param.name;
                         });

// One pipeline object keeps its work buffers frame to frame. A frame seen again, after a
// frame of another size (NYU is 560x425) has resized those buffers, must come out bit for
// bit as the first time: no state of one frame leaks into the next.
TEST(OrganizedExactness, SamePipelineTwiceGivesIdenticalLabels) {
  const LoadedFrame learn0 = load(kFrames[0]);
  const LoadedFrame nyu = load(kFrames[3]);
  GreenSegParameters parameters;
  parameters.search = SearchMethod::kOrganized;
  GreenSegPipeline pipeline(parameters);
  GreenSegResult first, other, again;

  pipeline.setExtrinsics(learn0.extrinsics.cast<float>());
  pipeline.compute(learn0.cloud, first);
  pipeline.setExtrinsics(nyu.extrinsics.cast<float>());
  pipeline.compute(nyu.cloud, other);
  pipeline.setExtrinsics(learn0.extrinsics.cast<float>());
  pipeline.compute(learn0.cloud, again);
  EXPECT_EQ(labelsOf(first), labelsOf(again));
  EXPECT_EQ(first.exact_points, again.exact_points);
  EXPECT_EQ(first.label_counts, again.label_counts);
  // rho bit for bit (NaN where not computed, so no operator==).
  ASSERT_EQ(first.rho.size(), again.rho.size());
  EXPECT_EQ(std::memcmp(first.rho.data(), again.rho.data(), first.rho.size() * sizeof(float)), 0);

  // The same result object refilled (what a recording does) also gives the same labels.
  pipeline.compute(learn0.cloud, again);
  EXPECT_EQ(labelsOf(first), labelsOf(again));
  EXPECT_EQ(again.cloud->width, learn0.cloud.width);
  EXPECT_EQ(again.cloud->height, learn0.cloud.height);
}

}  // namespace
}  // namespace pcl_greenseg::test
