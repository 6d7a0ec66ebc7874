// The temporal-consistency ground truth (Sec. 4.4.1) on a hand-built sequence: a robot moving
// 0.1 m per frame along world x past a fixed row of 5 cm voxels, so every voxel is seen at a
// different base_link x in every frame (2 voxels further back each frame).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <nlohmann/json.hpp>

#include "pcl_greenseg/evaluation/temporal_ground_truth.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/tum_trajectory.h"
#include "temp_folder.h"

using pcl_greenseg::PsiDenominator;
using pcl_greenseg::TemporalGroundTruth;
using pcl_greenseg::WindowEdges;
using Cloud = pcl::PointCloud<pcl::PointXYZL>;

namespace {

constexpr std::uint32_t U = 0, G = 1, O = 2;
constexpr std::size_t kFrames = 12;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// Slots of the 4 x 4 organized frame (row-major), one voxel each unless said:
///  0 A  ground in every frame
///  1 B  ground, obstacle in frames 1 and 6 (a flicker in 2 of 10)
///  2 C  obstacle, unseen (NaN) in frames 4 and 5 (seen in 8 of 10)
///  3-5 D  ground, ground, obstacle: the frame's majority is ground
///  6-7 T  ground, obstacle: a tie, voted obstacle
///  8-11 E  one ground point and three label-0 points
///  12-13 F  two label-0 points only
///  14 G  ground in frames 0-4, obstacle in 5-11
///  15 a NaN point labelled ground
enum Slot { kA = 0, kB = 1, kC = 2, kD = 3, kT = 6, kE = 8, kF = 12, kG = 14, kNaNSlot = 15 };

/// World centre of voxel row `row` (y), plus an x offset inside the voxel.
Eigen::Vector3d world(int row, double dx = 0.0) {
  return Eigen::Vector3d(1.025 + dx, 0.025 + 0.1 * row, 0.025);
}

Eigen::Isometry3d pose(std::size_t frame) {
  Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
  world_T_base.translation() = Eigen::Vector3d(0.1 * static_cast<double>(frame), 0.0, 0.0);
  return world_T_base;
}

Cloud makeFrame(std::size_t f) {
  Cloud cloud(4, 4);
  const Eigen::Isometry3d base_T_world = pose(f).inverse();
  auto set = [&](int slot, const Eigen::Vector3d& w, std::uint32_t label) {
    const Eigen::Vector3f p = (base_T_world * w).cast<float>();
    cloud[slot].x = p.x();
    cloud[slot].y = p.y();
    cloud[slot].z = p.z();
    cloud[slot].label = label;
  };
  set(kA, world(0), G);
  set(kB, world(1), (f == 1 || f == 6) ? O : G);
  set(kC, world(2), O);
  if (f == 4 || f == 5) cloud[kC].x = cloud[kC].y = cloud[kC].z = kNaN;
  set(kD, world(3, -0.01), G);
  set(kD + 1, world(3, 0.0), G);
  set(kD + 2, world(3, 0.01), O);
  set(kT, world(4, -0.01), G);
  set(kT + 1, world(4, 0.01), O);
  set(kE, world(5, -0.015), G);
  for (int i = 1; i < 4; ++i) set(kE + i, world(5, -0.015 + 0.01 * i), U);
  set(kF, world(6, -0.01), U);
  set(kF + 1, world(6, 0.01), U);
  set(kG, world(7), f < 5 ? G : O);
  set(kNaNSlot, world(8), G);
  cloud[kNaNSlot].x = cloud[kNaNSlot].y = cloud[kNaNSlot].z = kNaN;
  cloud.is_dense = false;
  return cloud;
}

/// A fresh TemporalGroundTruth over the whole sequence.
void addSequence(TemporalGroundTruth<pcl::PointXYZL>& truth) {
  for (std::size_t f = 0; f < kFrames; ++f) ASSERT_TRUE(truth.addFrame(makeFrame(f), pose(f)));
}

/// The truth labels of frame t.
std::vector<std::uint32_t> truthOf(TemporalGroundTruth<pcl::PointXYZL>& truth, std::size_t t) {
  const Cloud::ConstPtr input = pcl::make_shared<Cloud>(makeFrame(t));
  truth.setInputCloud(input);
  Cloud output;
  EXPECT_TRUE(truth.compute(t, output));
  std::vector<std::uint32_t> labels;
  for (const auto& p : output) labels.push_back(p.label);
  return labels;
}

/// The expected truth of frame t with the default options, B and G as given.
std::vector<std::uint32_t> expected(std::uint32_t b, std::uint32_t c, std::uint32_t g,
                                    std::uint32_t e_unlabelled = U) {
  return {G, b, c, G, G, G, O, O, G, e_unlabelled, e_unlabelled, e_unlabelled, U, U, g, U};
}

}  // namespace

TEST(TemporalGroundTruth, WindowsShiftOrClipAtTheEnds) {
  TemporalGroundTruth<pcl::PointXYZL> truth;
  using W = std::pair<std::size_t, std::size_t>;
  EXPECT_EQ(truth.windowOf(0, 12), W(0, 10));
  EXPECT_EQ(truth.windowOf(5, 12), W(0, 10));
  EXPECT_EQ(truth.windowOf(6, 12), W(1, 11));
  EXPECT_EQ(truth.windowOf(7, 12), W(2, 12));
  EXPECT_EQ(truth.windowOf(11, 12), W(2, 12));
  EXPECT_EQ(truth.windowOf(3, 6), W(0, 6));       // shorter than W: the whole sequence
  EXPECT_EQ(truth.windowOf(50, 100), W(45, 55));  // [t - W/2, t + W/2)
  truth.setWindowEdges(WindowEdges::kClip);
  EXPECT_EQ(truth.windowOf(0, 12), W(0, 5));
  EXPECT_EQ(truth.windowOf(3, 12), W(0, 8));
  EXPECT_EQ(truth.windowOf(8, 12), W(3, 12));
  EXPECT_EQ(truth.windowOf(11, 12), W(6, 12));
  EXPECT_EQ(truth.windowOf(50, 100), W(45, 55));
  truth.setWindow(5);  // odd W: floor(W/2) = 2 before t, 2 after
  EXPECT_EQ(truth.windowOf(50, 100), W(48, 53));
}

TEST(TemporalGroundTruth, NineOfTenAcceptsEightOfTenDoesNot) {
  TemporalGroundTruth<pcl::PointXYZL> truth;
  addSequence(truth);
  // Windows: t 0-5 -> [0,10), t 6 -> [1,11), both holding B's flickers (8 of 10); t 7-11 ->
  // [2,12), only frame 6's (9 of 10). C is seen in 8 of 10 frames in every window; G holds
  // at most 7 of 10 of either label.
  for (std::size_t t = 0; t < kFrames; ++t) {
    const std::uint32_t b = t >= 7 ? G : U;
    EXPECT_EQ(truthOf(truth, t), expected(b, U, U)) << "frame " << t;
  }
}

TEST(TemporalGroundTruth, CoverageCountsLabelledPoints) {
  TemporalGroundTruth<pcl::PointXYZL> truth;
  addSequence(truth);
  truthOf(truth, 0);
  // Labelled, finite: A B C D(3) T(2) E(1) G = 10; defined: A D T E = 7.
  EXPECT_EQ(truth.getCoverage().labelled, 10u);
  EXPECT_EQ(truth.getCoverage().defined, 7u);
  EXPECT_DOUBLE_EQ(truth.getCoverage().coverage(), 0.7);
  EXPECT_EQ(truth.getCoverage().truth[U], 9u);
  EXPECT_EQ(truth.getCoverage().truth[G], 5u);
  EXPECT_EQ(truth.getCoverage().truth[O], 2u);
  EXPECT_EQ(truth.getCoverage().window_first, 0u);
  EXPECT_EQ(truth.getCoverage().window_last, 10u);
  truthOf(truth, 7);
  EXPECT_EQ(truth.getCoverage().defined, 8u);  // + B
  truthOf(truth, 4);
  EXPECT_EQ(truth.getCoverage().labelled, 9u);  // C unseen
}

TEST(TemporalGroundTruth, ObservedDenominatorAcceptsAVoxelSeenInEightFrames) {
  TemporalGroundTruth<pcl::PointXYZL> truth;
  truth.setDenominator(PsiDenominator::kObserved);
  addSequence(truth);
  for (std::size_t t = 0; t < kFrames; ++t) {
    const std::uint32_t b = t >= 7 ? G : U;              // B is seen in every frame
    const std::uint32_t c = (t == 4 || t == 5) ? U : O;  // NaN in frames 4 and 5
    EXPECT_EQ(truthOf(truth, t), expected(b, c, U)) << "frame " << t;
  }
}

TEST(TemporalGroundTruth, ClippedWindowsAreShorterAtTheEnds) {
  TemporalGroundTruth<pcl::PointXYZL> truth;
  truth.setWindowEdges(WindowEdges::kClip);
  addSequence(truth);
  // t 0: [0,5): G ground 5 of 5; B 4 of 5 (flicker 1); C 4 of 5 (unseen in 4).
  EXPECT_EQ(truthOf(truth, 0), expected(U, U, G));
  // t 1: [0,6): G ground 5 of 6.
  EXPECT_EQ(truthOf(truth, 1), expected(U, U, U));
  // t 7: [2,12): as shifted; B 9 of 10.
  EXPECT_EQ(truthOf(truth, 7), expected(G, U, U));
  // t 8: [3,12): B 8 of 9 < 0.9.
  EXPECT_EQ(truthOf(truth, 8), expected(U, U, U));
  // t 10: [5,12): G obstacle 7 of 7; C 6 of 7.
  EXPECT_EQ(truthOf(truth, 10), expected(U, U, O));
  // t 11: [6,12): G obstacle 6 of 6; C 6 of 6; B 5 of 6.
  EXPECT_EQ(truthOf(truth, 11), expected(U, O, O));
}

TEST(TemporalGroundTruth, PsiMinIsTheShareOfTheWindow) {
  TemporalGroundTruth<pcl::PointXYZL> truth;
  truth.setPsiMin(0.8);
  addSequence(truth);
  // 8 of 10 now passes: B and C everywhere; G's 7 of 10 still does not.
  EXPECT_EQ(truthOf(truth, 0), expected(G, O, U));
  truth.setPsiMin(1.0);
  EXPECT_EQ(truthOf(truth, 7), expected(U, U, U));
  truth.setPsiMin(0.5);  // G: 5 ground, 5 obstacle in [0,10): a tie is undefined
  EXPECT_EQ(truthOf(truth, 0), expected(G, O, U));
  EXPECT_EQ(truthOf(truth, 6), expected(G, O, O));  // [1,11): obstacle 6 of 10
}

TEST(TemporalGroundTruth, UnlabelledPointsCanTakeTheirVoxelsTruth) {
  TemporalGroundTruth<pcl::PointXYZL> truth;
  truth.setLabelUnlabelledPoints(true);
  addSequence(truth);
  // E's label-0 points join E's ground; F's voxel never had a vote.
  EXPECT_EQ(truthOf(truth, 0), expected(U, U, U, G));
  EXPECT_EQ(truth.getCoverage().labelled, 10u);
  EXPECT_EQ(truth.getCoverage().defined, 7u);
}

TEST(TemporalGroundTruth, SlidingInAnyOrderEqualsAFreshWindow) {
  TemporalGroundTruth<pcl::PointXYZL> sliding;
  sliding.setWindowEdges(WindowEdges::kClip);
  addSequence(sliding);
  for (const std::size_t t : {11u, 0u, 6u, 7u, 3u, 10u, 5u, 9u, 1u}) {
    TemporalGroundTruth<pcl::PointXYZL> fresh;
    fresh.setWindowEdges(WindowEdges::kClip);
    addSequence(fresh);
    EXPECT_EQ(truthOf(sliding, t), truthOf(fresh, t)) << "frame " << t;
  }
}

TEST(TemporalGroundTruth, OrganizedInputStaysOrganized) {
  TemporalGroundTruth<pcl::PointXYZL> truth;
  addSequence(truth);
  const Cloud::ConstPtr input = pcl::make_shared<Cloud>(makeFrame(3));
  truth.setInputCloud(input);
  Cloud output;
  ASSERT_TRUE(truth.compute(3, output));
  EXPECT_EQ(output.width, 4u);
  EXPECT_EQ(output.height, 4u);
  EXPECT_FALSE(output.is_dense);
  EXPECT_TRUE(std::isnan(output[kNaNSlot].x));
  EXPECT_EQ(output[kNaNSlot].label, U);  // labelled ground, but no position
  for (std::size_t i = 0; i < output.size(); ++i) {
    if (i == kNaNSlot) continue;
    EXPECT_EQ(output[i].getVector3fMap(), (*input)[i].getVector3fMap()) << i;
  }
}

TEST(TemporalGroundTruth, IndicesLimitTheTruth) {
  TemporalGroundTruth<pcl::PointXYZL> truth;
  addSequence(truth);
  const Cloud::ConstPtr input = pcl::make_shared<Cloud>(makeFrame(0));
  truth.setInputCloud(input);
  truth.setIndices(pcl::make_shared<pcl::Indices>(pcl::Indices{kD, kT}));
  Cloud output;
  ASSERT_TRUE(truth.compute(0, output));
  std::vector<std::uint32_t> labels;
  for (const auto& p : output) labels.push_back(p.label);
  EXPECT_EQ(labels, std::vector<std::uint32_t>({U, U, U, G, U, U, O, U, U, U, U, U, U, U, U, U}));
  EXPECT_EQ(truth.getCoverage().labelled, 2u);
}

TEST(TemporalGroundTruth, RotatingPosesMeetInTheWorldNotInBaseLink) {
  // The robot spins 90 degrees a frame about a world point. P is fixed in the world (its
  // base_link coordinates turn); Q is fixed in base_link (it sweeps four world voxels).
  TemporalGroundTruth<pcl::PointXYZL> truth;
  truth.setWindow(4);
  std::vector<Eigen::Isometry3d> poses;
  const Eigen::Vector3d p_world(2.525, -1.075, 0.025);
  for (std::size_t f = 0; f < 4; ++f) {
    Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
    world_T_base.translation() = Eigen::Vector3d(2.0, -1.0, 0.0);
    world_T_base.linear() =
        Eigen::AngleAxisd(M_PI / 2 * static_cast<double>(f), Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    poses.push_back(world_T_base);
    Cloud cloud;
    pcl::PointXYZL p;
    p.getVector3fMap() = (world_T_base.inverse() * p_world).cast<float>();
    p.label = G;
    cloud.push_back(p);
    pcl::PointXYZL q;
    q.getVector3fMap() = Eigen::Vector3f(0.525F, 0.025F, 0.025F);
    q.label = O;
    cloud.push_back(q);
    ASSERT_TRUE(truth.addFrame(cloud, world_T_base));
  }
  Cloud::Ptr input = pcl::make_shared<Cloud>();
  pcl::PointXYZL p;
  p.getVector3fMap() = (poses[2].inverse() * p_world).cast<float>();
  p.label = G;
  input->push_back(p);
  pcl::PointXYZL q;
  q.getVector3fMap() = Eigen::Vector3f(0.525F, 0.025F, 0.025F);
  q.label = O;
  input->push_back(q);
  truth.setInputCloud(input);
  Cloud output;
  ASSERT_TRUE(truth.compute(2, output));
  EXPECT_EQ(output[0].label, G);
  EXPECT_EQ(output[1].label, U);
}

TEST(TemporalGroundTruth, RefusesBadFramesAndUnaddedWindows) {
  TemporalGroundTruth<pcl::PointXYZL> truth;
  Cloud bad = makeFrame(0);
  bad[kA].label = 5;
  EXPECT_FALSE(truth.addFrame(bad, pose(0)));
  Eigen::Isometry3d nan_pose = pose(0);
  nan_pose.translation().x() = std::nan("");
  EXPECT_FALSE(truth.addFrame(makeFrame(0), nan_pose));
  Cloud far = makeFrame(0);
  far[kA].x = 1e6F;  // 2e7 voxels out
  EXPECT_FALSE(truth.addFrame(far, pose(0)));
  EXPECT_EQ(truth.getNumberOfFrames(), 0u);

  // A streaming caller: 12 frames announced, 9 added; frame 3's window [0,10) is incomplete.
  truth.setSequenceLength(kFrames);
  for (std::size_t f = 0; f < 9; ++f) ASSERT_TRUE(truth.addFrame(makeFrame(f), pose(f)));
  const Cloud::ConstPtr input = pcl::make_shared<Cloud>(makeFrame(3));
  truth.setInputCloud(input);
  Cloud output;
  EXPECT_FALSE(truth.compute(3, output));
  ASSERT_TRUE(truth.addFrame(makeFrame(9), pose(9)));
  EXPECT_TRUE(truth.compute(3, output));
  EXPECT_FALSE(truth.compute(12, output));
  truth.setPsiMin(0.0);
  EXPECT_FALSE(truth.compute(3, output));
  truth.setPsiMin(0.9);
  truth.setWindow(0);
  EXPECT_FALSE(truth.compute(3, output));
  truth.setWindow(10);
  truth.setVoxelSize(0.1);  // votes were binned at 5 cm: they are dropped
  EXPECT_EQ(truth.getNumberOfFrames(), 0u);
}

TEST(TemporalGroundTruth, PointXYZRGBLIsInstantiated) {
  TemporalGroundTruth<pcl::PointXYZRGBL> truth;
  pcl::PointCloud<pcl::PointXYZRGBL> cloud;
  pcl::PointXYZRGBL p;
  p.x = p.y = p.z = 0.025F;
  p.label = G;
  cloud.push_back(p);
  truth.setWindow(2);
  ASSERT_TRUE(truth.addFrame(cloud, Eigen::Isometry3d::Identity()));
  ASSERT_TRUE(truth.addFrame(cloud, Eigen::Isometry3d::Identity()));
  truth.setInputCloud(pcl::make_shared<pcl::PointCloud<pcl::PointXYZRGBL>>(cloud));
  pcl::PointCloud<pcl::PointXYZRGBL> output;
  ASSERT_TRUE(truth.compute(1, output));
  EXPECT_EQ(output[0].label, G);
}

// ---- the tool ---------------------------------------------------------------------------

namespace {

namespace fs = std::filesystem;

std::string quote(const std::string& arg) {
  std::string quoted = "'";
  for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct ToolRun {
  int status = -1;
  std::string out, err;
};

class GroundTruthTool : public pcl_greenseg::test::TempFolderTest {
 protected:
  void SetUp() override {
    TempFolderTest::SetUp();
    fs::create_directories(path("in"));
    std::vector<pcl_greenseg::TumPose> poses;
    for (std::size_t f = 0; f < kFrames; ++f) {
      char name[32];
      std::snprintf(name, sizeof(name), "frame_%06zu.pcd", f);
      writeFrame(path("in/") + name, makeFrame(f));
      pcl_greenseg::TumPose pose;
      pose.timestamp = 0.1 * static_cast<double>(f);
      pose.pose = ::pose(f);
      poses.push_back(pose);
    }
    std::string error;
    ASSERT_TRUE(pcl_greenseg::saveTumTrajectory(path("base_trajectory.txt"), poses, error))
        << error;
  }

  /// As PointXYZRGBL, rgb = the slot, to see that every field but the label is carried.
  static void writeFrame(const std::string& file, const Cloud& cloud) {
    pcl::PointCloud<pcl::PointXYZRGBL> rgbl(cloud.width, cloud.height);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      rgbl[i].getVector3fMap() = cloud[i].getVector3fMap();
      rgbl[i].label = cloud[i].label;
      rgbl[i].r = static_cast<std::uint8_t>(i);
    }
    rgbl.is_dense = false;
    ASSERT_EQ(pcl::io::savePCDFileBinary(file, rgbl), 0);
  }

  ToolRun run(const std::vector<std::string>& args) {
    std::string command = quote(std::string(PCL_GREENSEG_TOOLS_DIR) + "/pcl_greenseg_ground_truth");
    for (const std::string& a : args) command += " " + quote(a);
    command += " > " + quote(path("stdout.txt")) + " 2> " + quote(path("stderr.txt"));
    ToolRun r;
    const int raw = std::system(command.c_str());
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = readFile(path("stdout.txt"));
    r.err = readFile(path("stderr.txt"));
    return r;
  }

  /// The tool must fail with one error line holding `part`, writing no truth file.
  void expectFailure(const std::vector<std::string>& args, const std::string& part) {
    const ToolRun r = run(args);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_EQ(r.err.rfind("pcl_greenseg_ground_truth: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    if (fs::exists(path("out"))) {
      EXPECT_TRUE(fs::is_empty(path("out")));
    }
  }

  std::vector<std::string> base() {
    return {"-input_dir",  path("in"), "-trajectory", path("base_trajectory.txt"),
            "-output_dir", path("out")};
  }

  std::vector<std::uint32_t> outputLabels(std::size_t f) {
    char name[32];
    std::snprintf(name, sizeof(name), "out/frame_%06zu.pcd", f);
    pcl::PointCloud<pcl::PointXYZRGBL> cloud;
    EXPECT_EQ(pcl::io::loadPCDFile(path(name), cloud), 0);
    EXPECT_EQ(cloud.width, 4u);
    EXPECT_EQ(cloud.height, 4u);
    std::vector<std::uint32_t> labels;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      EXPECT_EQ(cloud[i].r, i);
      labels.push_back(cloud[i].label);
    }
    return labels;
  }
};

}  // namespace

TEST_F(GroundTruthTool, WritesTruthFramesAndCoverage) {
  const ToolRun r = run(base());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  for (std::size_t t = 0; t < kFrames; ++t)
    EXPECT_EQ(outputLabels(t), expected(t >= 7 ? G : U, U, U)) << "frame " << t;
  EXPECT_NE(r.out.find("frame_000000.pcd: window [0, 10) labelled 10 defined 7 coverage 0.7000 "
                       "(ground 5, obstacle 2, above 0, noise 0)\n"),
            std::string::npos)
      << r.out;
  // 12 frames x 10 labelled (9 in frames 4, 5); defined 7 a frame, + B in frames 7-11.
  EXPECT_NE(r.out.find("total (12 frames): window [0, 12) labelled 118 defined 89 coverage 0.7542"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 13);
  EXPECT_EQ(std::distance(fs::directory_iterator(path("out")), fs::directory_iterator()), 12);
}

TEST_F(GroundTruthTool, JsonAndOptions) {
  std::vector<std::string> args = base();
  for (const char* a : {"-denominator", "observed", "-window_edges", "clip", "-json"})
    args.push_back(a);
  const ToolRun r = run(args);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["frames"].size(), kFrames);
  EXPECT_EQ(j["frames"][0]["name"], "frame_000000.pcd");
  EXPECT_EQ(j["frames"][0]["window"], nlohmann::json({0, 5}));
  // Clip + observed at t 0: C 4 of 4 and G 5 of 5 join A D T E.
  EXPECT_EQ(j["frames"][0]["defined"], 9);
  EXPECT_DOUBLE_EQ(j["frames"][0]["coverage"].get<double>(), 0.9);
  EXPECT_EQ(j["frames"][0]["truth"]["obstacle"], 3);
  EXPECT_EQ(j["denominator"], "observed");
  EXPECT_EQ(j["window_edges"], "clip");
  EXPECT_EQ(j["window"], 10);
  EXPECT_EQ(outputLabels(0), expected(U, O, G));
}

TEST_F(GroundTruthTool, CameraTrajectoryAndMountGiveTheSameTruth) {
  const pcl_greenseg::Extrinsics base_T_cam = pcl_greenseg::fromXyzRpy(0.2, 0.05, 0.6, 1, 30, 5);
  std::string error;
  ASSERT_TRUE(pcl_greenseg::saveExtrinsicsFile(path("mount.yaml"), base_T_cam, error)) << error;
  std::vector<pcl_greenseg::TumPose> camera;
  for (std::size_t f = 0; f < kFrames; ++f) {
    pcl_greenseg::TumPose pose;
    pose.timestamp = static_cast<double>(f);
    pose.pose = ::pose(f) * base_T_cam;
    camera.push_back(pose);
  }
  ASSERT_TRUE(pcl_greenseg::saveTumTrajectory(path("trajectory.txt"), camera, error)) << error;
  const ToolRun r = run({"-input_dir", path("in"), "-camera_trajectory", path("trajectory.txt"),
                         "-extrinsics_file", path("mount.yaml"), "-output_dir", path("out")});
  ASSERT_EQ(r.status, 0) << r.err;
  for (std::size_t t = 0; t < kFrames; ++t)
    EXPECT_EQ(outputLabels(t), expected(t >= 7 ? G : U, U, U)) << "frame " << t;
}

TEST_F(GroundTruthTool, BadInputIsOneLineAndNoOutput) {
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base();
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  expectFailure({"-input_dir", path("none"), "-trajectory", path("base_trajectory.txt"),
                 "-output_dir", path("out")},
                "none: not a readable folder");
  expectFailure(with({"-psi_min", "1.5"}), "-psi_min '1.5' is not in (0, 1]");
  expectFailure(with({"-psi_min", "abc"}), "-psi_min 'abc' is not a positive number");
  expectFailure(with({"-voxel", "-0.05"}), "-voxel '-0.05' is not a positive number");
  expectFailure(with({"-window", "2.5"}), "-window '2.5' is not a whole number");
  expectFailure(with({"-denominator", "all"}), "unknown -denominator all (window, observed)");
  expectFailure(with({"-window_edges", "wrap"}), "unknown -window_edges wrap");
  expectFailure(with({"-psi"}), "unknown option -psi");
  expectFailure(with({"-camera_trajectory", path("base_trajectory.txt")}),
                "give either -trajectory or -camera_trajectory");
  expectFailure({"-input_dir", path("in"), "-camera_trajectory", path("base_trajectory.txt"),
                 "-output_dir", path("out")},
                "-camera_trajectory and -extrinsics_file go together");

  // One pose too few.
  std::ifstream in(path("base_trajectory.txt"));
  std::string text, line;
  for (int n = 0; std::getline(in, line) && n < 12; ++n) text += line + "\n";  // header + 11
  writeFile("short.txt", text);
  expectFailure(
      {"-input_dir", path("in"), "-trajectory", path("short.txt"), "-output_dir", path("out")},
      "in has 12 clouds but " + path("short.txt") + " has 11 poses");
  writeFile("broken.txt", "0 0 0 0 0 0 0 1\n1 0 0 x 0 0 0 1\n");
  expectFailure(
      {"-input_dir", path("in"), "-trajectory", path("broken.txt"), "-output_dir", path("out")},
      "broken.txt: line 2: tz ('x') is not a finite number");
  expectFailure({"-input_dir", path("in"), "-trajectory", path("base_trajectory.txt"),
                 "-output_dir", path("in")},
                "refusing to overwrite the input");

  // A bad label in the last frame: earlier truths were computed, none may be left behind.
  Cloud bad = makeFrame(11);
  bad[kA].label = 7;
  writeFrame(path("in/frame_000011.pcd"), bad);
  expectFailure(base(), "frame_000011.pcd: point 0 has label 7, not a greenseg label (0-4)");
  writeFile("in/frame_000011.pcd", "not a pcd");
  expectFailure(base(), "frame_000011.pcd");
}
