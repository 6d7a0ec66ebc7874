// The depth inputs of the tools: depth images and RealSense .bag recordings, real ones and
// broken ones.

#include <filesystem>
#include <fstream>

#include "tool_test_support.h"

namespace pcl_greenseg::test {
namespace {

const std::string kData = PCL_GREENSEG_TEST_DATA_DIR;
const std::string kConfig = std::string(PCL_GREENSEG_TEST_DATA_DIR) + "/../config";
const std::string kBag = kData + "/realsense_d435/single_depth_color_640x480.bag";
const std::string kD435Png = kData + "/realsense_d435/Depth_0_0_z16.png";

class DepthTools : public ToolTest {};

TEST_F(DepthTools, DepthImageBecomesAnOrganizedCloudThatReprojects) {
  const ToolRun r =
      run("pcl_greenseg_depth2pcd", {"-depth", kD435Png, "-intrinsics",
                                     kConfig + "/intrinsics_d435_640x480.json", path("d435.pcd")});
  ASSERT_EQ(r.status, 0) << r.err;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(path("d435.pcd"), cloud), 0);
  ASSERT_EQ(cloud.width, 640U);
  ASSERT_EQ(cloud.height, 480U);
  std::size_t valid = 0;
  for (std::uint32_t v = 0; v < cloud.height; ++v)
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      const auto& p = cloud.at(u, v);
      if (!std::isfinite(p.z)) continue;
      ++valid;
      ASSERT_NEAR(p.x * 390.431 / p.z + 331.388, u, 1e-3);
      ASSERT_NEAR(p.y * 390.431 / p.z + 242.187, v, 1e-3);
    }
  EXPECT_GT(valid, 250000U);

  // -stride 2 keeps it organized at half the size.
  const ToolRun half = run("pcl_greenseg_depth2pcd", {"-depth", kD435Png, "-intrinsics",
                                                      kConfig + "/intrinsics_d435_640x480.json",
                                                      "-stride", "2", path("half.pcd")});
  ASSERT_EQ(half.status, 0) << half.err;
  ASSERT_EQ(pcl::io::loadPCDFile(path("half.pcd"), cloud), 0);
  EXPECT_EQ(cloud.width, 320U);
  EXPECT_EQ(cloud.height, 240U);
}

TEST_F(DepthTools, BagFramesComeOutInOrderAndMatchThePng) {
  const ToolRun r = run("pcl_greenseg_depth2pcd", {"-bag", kBag, "-output_dir", path("frames")});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "frames" / "frame_000000.pcd"));
  EXPECT_TRUE(fs::exists(dir_ / "frames" / "frame_000001.pcd"));
  EXPECT_FALSE(fs::exists(dir_ / "frames" / "frame_000002.pcd"));
  // The first bag frame is the PNG's image: the same cloud.
  ASSERT_EQ(
      run("pcl_greenseg_depth2pcd", {"-depth", kD435Png, "-intrinsics",
                                     kConfig + "/intrinsics_d435_640x480.json", path("png.pcd")})
          .status,
      0);
  pcl::PointCloud<pcl::PointXYZ> from_bag, from_png;
  ASSERT_EQ(pcl::io::loadPCDFile((dir_ / "frames" / "frame_000000.pcd").string(), from_bag), 0);
  ASSERT_EQ(pcl::io::loadPCDFile(path("png.pcd"), from_png), 0);
  ASSERT_EQ(from_bag.size(), from_png.size());
  for (std::size_t i = 0; i < from_bag.size(); ++i) {
    if (!std::isfinite(from_png[i].z)) {
      ASSERT_FALSE(std::isfinite(from_bag[i].z));
      continue;
    }
    ASSERT_NEAR(from_bag[i].z, from_png[i].z, 1e-6);  // both intrinsics hold the bag's values
  }
}

TEST_F(DepthTools, GreenSegRunsOnARecordingAndSaysThereIsNoFloor) {
  const ToolRun r = run("pcl_greenseg", {"-bag", kBag, "-output_dir", path("labels"), "-extrinsics",
                                         "0.4,0,0.5,0,30,0", "-method", "base"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(linesOf(r.out).size(), 2U);
  EXPECT_NE(r.out.find("no plane"), std::string::npos) << r.out;
  const auto labelled = readGreenSegCloud(dir_ / "labels" / "frame_000001.pcd");
  EXPECT_EQ(labelled.width, 640U);
  for (const auto& p : labelled) ASSERT_NE(p.label, 1U);  // a wall corner: nothing is ground
}

TEST_F(DepthTools, EveryComparisonMethodRunsOnARecordingAndADepthImage) {
  // The wall corner of the bag: the column scan leaves almost every column at once (a wall
  // rises right in front); PCL's perpendicular-plane RANSAC accepts a wall 28 deg from level,
  // which the base stage refuses (its Eq. 7 refit leaves the prior).
  for (const std::string method : {"column_scan", "sac_plane", "organized_multiplane"}) {
    const ToolRun r = run("pcl_greenseg", {"-bag", kBag, "-output_dir", path("bag_" + method),
                                           "-extrinsics", "0.4,0,0.5,0,30,0", "-method", method});
    ASSERT_EQ(r.status, 0) << method << ": " << r.err;
    EXPECT_EQ(linesOf(r.out).size(), 2U) << r.out;
    const auto labelled = readGreenSegCloud(dir_ / ("bag_" + method) / "frame_000000.pcd");
    EXPECT_EQ(labelled.height, 480U);
    std::size_t ground = 0;
    for (const auto& p : labelled) ground += p.label == 1U;
    if (method == "sac_plane") {
      EXPECT_GT(ground, 50000U);
    } else {
      EXPECT_LT(ground, 1000U) << method;
    }
    const ToolRun nyu =
        run("pcl_greenseg", {"-depth", kData + "/rgbd/nyu_dining_rawdepth.png", "-intrinsics",
                             kConfig + "/intrinsics_nyu_crop.json", "-extrinsics_file",
                             kData + "/rgbd/nyu_dining.extrinsics.yaml", "-method", method, "-json",
                             path("nyu_" + method + ".pcd")});
    ASSERT_EQ(nyu.status, 0) << method << ": " << nyu.err;
    EXPECT_NE(nyu.out.find("\"method\":\"" + method + "\""), std::string::npos) << nyu.out;
    {  // the tiled floor (67,640 points for the base stage)
      const auto floor = readGreenSegCloud(path("nyu_" + method + ".pcd"));
      std::size_t floor_ground = 0;
      for (const auto& p : floor) floor_ground += p.label == 1U;
      // OMPS (in the camera frame) splits the floor into two coplanar regions and keeps
      // the larger: 24,730 points when measured.
      EXPECT_GT(floor_ground, method == "organized_multiplane" ? 20000U : 60000U) << method;
    }
  }
}

TEST_F(DepthTools, GreenSegFindsTheFloorOfARealDepthImage) {
  const ToolRun r =
      run("pcl_greenseg", {"-depth", kData + "/rgbd/nyu_dining_rawdepth.png", "-intrinsics",
                           kConfig + "/intrinsics_nyu_crop.json", "-extrinsics_file",
                           kData + "/rgbd/nyu_dining.extrinsics.yaml", "-method", "base", "-json",
                           path("nyu.pcd")});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"found\":true"), std::string::npos) << r.out;
  const auto labelled = readGreenSegCloud(path("nyu.pcd"));
  EXPECT_EQ(labelled.width, 560U);
  EXPECT_EQ(labelled.height, 425U);
  std::size_t ground = 0;
  for (const auto& p : labelled) ground += p.label == 1U;
  EXPECT_GT(ground, 50000U);  // the tiled floor
}

TEST_F(DepthTools, BrokenDepthInputsFailWithOneLineAndNoOutput) {
  const std::string k = kConfig + "/intrinsics_d435_640x480.json";
  const auto expectFailure = [&](const std::vector<std::string>& args) {
    std::vector<std::string> all = args;
    all.push_back(path("out.pcd"));
    for (const char* tool : {"pcl_greenseg_depth2pcd", "pcl_greenseg"}) {
      const ToolRun r = run(tool, all);
      EXPECT_TRUE(failedWithOneErrorLine(r)) << tool << ' ' << ::testing::PrintToString(args);
      EXPECT_FALSE(fs::exists(path("out.pcd")));
    }
  };
  expectFailure({"-depth", kD435Png});                               // no intrinsics
  expectFailure({"-depth", path("missing.png"), "-intrinsics", k});  // missing file
  expectFailure(
      {"-depth", kData + "/realsense_d435/Color_0_0_rgb.png", "-intrinsics", k});  // colour
  expectFailure(
      {"-depth", kData + "/rgbd/nyu_dining_rawdepth.png", "-intrinsics", k});  // 560x425 vs 640x480
  expectFailure({"-depth", kD435Png, "-intrinsics", k, "-stride", "0"});
  expectFailure({"-depth", kD435Png, "-intrinsics", k, "-bag", kBag});
  std::ofstream(path("text.png")) << "not an image\n";
  expectFailure({"-depth", path("text.png"), "-intrinsics", k});
}

TEST_F(DepthTools, TruncatedBagDeliversTheFramesBeforeTheDamage) {
  const std::string bytes = fileBytes(kBag);
  // Cut inside the second depth frame's data: find where the second frame starts by trying
  // cut points from the end until exactly one frame comes out.
  bool checked = false;
  for (std::size_t keep = bytes.size() - 1000; keep > bytes.size() / 4; keep -= bytes.size() / 16) {
    std::ofstream(path("cut.bag"), std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(keep));
    fs::remove_all(dir_ / "frames");
    const ToolRun r =
        run("pcl_greenseg_depth2pcd", {"-bag", path("cut.bag"), "-output_dir", path("frames")});
    EXPECT_TRUE(failedWithOneErrorLine(r)) << keep;
    if (fs::exists(dir_ / "frames" / "frame_000000.pcd")) checked = true;
  }
  EXPECT_TRUE(checked) << "no cut point left a whole first frame";
}

}  // namespace
}  // namespace pcl_greenseg::test
