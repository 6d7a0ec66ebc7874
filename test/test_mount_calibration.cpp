// Mount calibration from the floor: built frames seen from a known mount, the file it writes,
// the tool's failures, and real mOSD frames against their calibrated mounts.

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "pcl_greenseg/calibration/mount_calibration.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "synthetic_scenes.h"
#include "temp_folder.h"
#include "tool_test_support.h"

namespace pcl_greenseg::test {
namespace {

// The known mount of the built frames: 0.55 m up, 35 deg down, rolled 3 deg.
constexpr double kHeight = 0.55, kPitch = 35.0, kRoll = 3.0;
constexpr double kHeightTolerance = 1e-3, kAngleTolerance = 0.05;

/// A frame built in base_link, stored in the optical frame of the mount (x, y, yaw 0).
Cloud toOptical(const Cloud& base, double height, double pitch, double roll) {
  const Eigen::Isometry3f to_optical =
      fromXyzRpy(0.0, 0.0, height, roll, pitch, 0.0).inverse().cast<float>();
  Cloud optical = base;
  for (auto& p : optical) p.getVector3fMap() = to_optical * p.getVector3fMap();
  return optical;
}

/// Floor z = 0 ahead of the robot, a box on it, and ghosts 5-10 cm below it on the far side:
/// both inside h_ground = 12 cm, so only the tight refit band keeps them out.
Cloud floorScene(float y0 = -0.8F, float y1 = 0.8F) {
  Cloud cloud;
  addFloor(cloud, 0.4F, 2.4F, y0, y1, 0.02F);
  addBox(cloud, 1.0F, 1.2F, -0.1F, 0.1F, 0.25F, 0.025F);  // rows at 0, 2.5 cm, ...: off the band
  addScatter(cloud, 150, 2.0F, 2.4F, 0.2F, 0.8F, -0.10F, -0.05F);
  finishUnorganized(cloud);
  return cloud;
}

void expectMount(const MountEstimate& e, double height, double pitch, double roll) {
  EXPECT_NEAR(e.height_m, height, kHeightTolerance);
  EXPECT_NEAR(e.pitch_deg, pitch, kAngleTolerance);
  EXPECT_NEAR(e.roll_deg, roll, kAngleTolerance);
}

TEST(MountCalibration, RecoversTheMountOfAFloorWithABoxAndGhosts) {
  const Cloud base = floorScene();
  MountCalibration calibration;
  calibration.addFrame(toOptical(base, kHeight, kPitch, kRoll));
  MountEstimate e;
  std::string error;
  ASSERT_TRUE(calibration.estimate(e, error)) << error;
  expectMount(e, kHeight, kPitch, kRoll);
  EXPECT_EQ(e.frames, 1U);
  EXPECT_TRUE(e.converged);
  EXPECT_LT(e.rms_m, 1e-4);
  // Every floor point is in the fit (the box's foot row at z = 0 too), no ghost, no wall above.
  std::size_t on_floor = 0;
  for (const auto& p : base) on_floor += p.z == 0.0F;
  EXPECT_EQ(e.floor_points, on_floor);
  // floor_in_camera: up, at the camera's height.
  EXPECT_NEAR(e.floor_in_camera.d, kHeight, kHeightTolerance);
  const Eigen::Vector3d up =
      fromXyzRpy(0, 0, kHeight, kRoll, kPitch, 0).linear().row(2).transpose();
  EXPECT_GT(e.floor_in_camera.normal.cast<double>().dot(up), 0.99999);
  const Extrinsics expected = fromXyzRpy(0.0, 0.0, kHeight, kRoll, kPitch, 0.0);
  EXPECT_TRUE(e.camera_to_base.matrix().isApprox(expected.matrix(), 1e-3));
}

TEST(MountCalibration, TheTightBandIsWhatKeepsBoxAndGhostsOut) {
  // The same scene with the refit band as wide as h_ground: the plane of the base stage.
  MountCalibration calibration;
  calibration.setRefitBand(0.12);
  calibration.addFrame(toOptical(floorScene(), kHeight, kPitch, kRoll));
  MountEstimate e;
  std::string error;
  ASSERT_TRUE(calibration.estimate(e, error)) << error;
  const bool off = std::abs(e.height_m - kHeight) > kHeightTolerance ||
                   std::abs(e.pitch_deg - kPitch) > kAngleTolerance ||
                   std::abs(e.roll_deg - kRoll) > kAngleTolerance;
  EXPECT_TRUE(off) << e.height_m << " " << e.pitch_deg << " " << e.roll_deg;
}

TEST(MountCalibration, ConvergesFromAGuessFarFromTheMount) {
  MountCalibration calibration;
  calibration.setInitialGuess(0.9, 15.0, -8.0);  // 20 deg of pitch off
  calibration.addFrame(toOptical(floorScene(), kHeight, kPitch, kRoll));
  MountEstimate e;
  std::string error;
  ASSERT_TRUE(calibration.estimate(e, error)) << error;
  expectMount(e, kHeight, kPitch, kRoll);
  EXPECT_TRUE(e.converged);
}

TEST(MountCalibration, UnobservablePartsComeFromTheUser) {
  MountCalibration calibration;
  calibration.setUnobservable(0.3, -0.1, 12.0);
  calibration.addFrame(toOptical(floorScene(), kHeight, kPitch, kRoll));
  MountEstimate e;
  std::string error;
  ASSERT_TRUE(calibration.estimate(e, error)) << error;
  expectMount(e, kHeight, kPitch, kRoll);
  const Extrinsics expected = fromXyzRpy(0.3, -0.1, e.height_m, e.roll_deg, e.pitch_deg, 12.0);
  EXPECT_TRUE(e.camera_to_base.matrix().isApprox(expected.matrix(), 1e-12));
}

TEST(MountCalibration, TwoFramesPoolTheirFloorPoints) {
  // Each half of the floor alone has fewer floor points than required (the right one with a
  // wall, so that it has enough points in all); together they suffice.
  const Cloud left = toOptical(floorScene(-0.8F, -0.02F), kHeight, kPitch, kRoll);
  Cloud right_base;
  addFloor(right_base, 0.4F, 2.4F, 0.0F, 0.8F, 0.02F);
  const std::size_t right_floor = right_base.size();
  for (int j = 0; j < 40; ++j)
    for (int k = 0; k < 60; ++k)
      right_base.push_back(
          point(2.6F, 0.02F * static_cast<float>(j), 0.05F + 0.02F * static_cast<float>(k)));
  finishUnorganized(right_base);
  const Cloud right = toOptical(right_base, kHeight, kPitch, kRoll);
  pcl::PointCloud<pcl::PointXYZ> right_xyz;  // any point type with x y z
  for (const auto& p : right) right_xyz.push_back(pcl::PointXYZ(p.x, p.y, p.z));
  const std::size_t needed = 6000;
  ASSERT_LT(right_floor, needed);
  ASSERT_GT(right.size(), needed);

  MountCalibration alone;
  alone.setMinFloorPoints(needed);
  alone.addFrame(right_xyz);
  MountEstimate e;
  std::string error;
  EXPECT_FALSE(alone.estimate(e, error));
  EXPECT_NE(error.find("floor points"), std::string::npos) << error;

  MountCalibration pooled;
  pooled.setMinFloorPoints(needed);
  pooled.addFrame(left);
  pooled.addFrame(right_xyz);
  ASSERT_TRUE(pooled.estimate(e, error)) << error;
  EXPECT_EQ(e.frames, 2U);
  EXPECT_GE(e.floor_points, needed);
  expectMount(e, kHeight, kPitch, kRoll);
}

TEST(MountCalibration, NoFloorInViewIsAnError) {
  MountCalibration calibration;
  MountEstimate e;
  e.height_m = -1.0;
  std::string error;
  EXPECT_FALSE(calibration.estimate(e, error));  // no frame at all
  EXPECT_NE(error.find("no frame"), std::string::npos) << error;

  // A wall 1.5 m ahead: vertical, far outside max_incline of any level-ish guess.
  Cloud wall;
  for (int j = 0; j < 60; ++j)
    for (int k = 0; k < 60; ++k)
      wall.push_back(point(1.5F, -0.6F + 0.02F * static_cast<float>(j),
                           0.05F + 0.02F * static_cast<float>(k)));
  finishUnorganized(wall);
  calibration.addFrame(toOptical(wall, kHeight, kPitch, kRoll));
  EXPECT_FALSE(calibration.estimate(e, error));
  EXPECT_NE(error.find("no floor within max_incline"), std::string::npos) << error;
  EXPECT_EQ(e.height_m, -1.0);  // untouched on failure

  // A ceiling 1 m above a camera that looks up: horizontal, but not below the camera.
  Cloud ceiling;
  addFloor(ceiling, 0.5F, 2.0F, -0.7F, 0.7F, 0.02F, 1.55F);
  finishUnorganized(ceiling);
  MountCalibration upward;
  upward.setInitialGuess(0.55, -30.0, 0.0);
  upward.addFrame(toOptical(ceiling, kHeight, -30.0, 0.0));
  EXPECT_FALSE(upward.estimate(e, error));
  EXPECT_NE(error.find("not below the camera"), std::string::npos) << error;

  // Too few points within the distance limits: the floor beyond max_distance_filtered.
  Cloud far_floor;
  addFloor(far_floor, 3.5F, 5.0F, -0.5F, 0.5F, 0.02F);
  finishUnorganized(far_floor);
  MountCalibration far;
  far.addFrame(toOptical(far_floor, kHeight, kPitch, kRoll));
  EXPECT_FALSE(far.estimate(e, error));
  EXPECT_NE(error.find("within the distance limits"), std::string::npos) << error;
}

class MountCalibrationFiles : public TempFolderTest {};

TEST_F(MountCalibrationFiles, TheWrittenFileLoadsBackAsTheSameMatrix) {
  MountCalibration calibration;
  calibration.addFrame(toOptical(floorScene(), kHeight, kPitch, kRoll));
  MountEstimate e;
  std::string error;
  ASSERT_TRUE(calibration.estimate(e, error)) << error;
  ASSERT_TRUE(saveExtrinsicsFile(path("mount.yaml"), e.camera_to_base, error)) << error;
  Extrinsics loaded;
  ASSERT_TRUE(loadExtrinsicsFile(path("mount.yaml"), loaded, error)) << error;
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column)
      EXPECT_EQ(loaded.matrix()(row, column), e.camera_to_base.matrix()(row, column));
}

// ---- real data ----------------------------------------------------------------------------

const std::string kMosd = std::string(PCL_GREENSEG_TEST_DATA_DIR) + "/mosd";

/// Height, pitch and roll of a fromXyzRpy-shaped matrix (yaw 0), from its up row.
void mountOf(const Extrinsics& e, double& height, double& pitch, double& roll) {
  const Eigen::Vector3d up = e.linear().row(2).transpose();
  height = e.translation().z();
  pitch = std::asin(-up.z()) * 180.0 / M_PI;
  roll = std::atan2(-up.x(), -up.y()) * 180.0 / M_PI;
}

TEST(MountCalibrationRealData, MosdFramesFromTheNominalMountMatchTheirCalibratedMounts) {
  std::map<std::string, Extrinsics> table;
  std::string error;
  ASSERT_TRUE(loadExtrinsicsTable(kMosd + "/extrinsics_calibrated.txt", table, error)) << error;
  for (const char* name : {"learn0.pcd", "learn33.pcd"}) {
    PCDCloud file;
    Cloud cloud;
    ASSERT_TRUE(loadPCD(kMosd + "/" + name, file, error)) << error;
    ASSERT_TRUE(toXYZL(file.blob, cloud, error)) << error;
    MountCalibration calibration;
    calibration.setInitialGuess(0.59, 38.5, 0.0);  // the nominal mOSD mount
    calibration.addFrame(cloud);
    MountEstimate e;
    ASSERT_TRUE(calibration.estimate(e, error)) << name << ": " << error;
    double height, pitch, roll;
    mountOf(table.at(name), height, pitch, roll);
    // Tolerances: about 3x what docs/calibration.md measures on the 13 learn frames.
    // Measured: learn0 -0.2 mm, -0.014 / -0.001 deg; learn33 -0.5 mm, -0.019 / -0.001 deg;
    // the worst of the 13 frames is 0.7 mm, 0.028 deg (pitch) and 0.025 deg (roll).
    EXPECT_NEAR(e.height_m, height, 1.5e-3) << name;
    EXPECT_NEAR(e.pitch_deg, pitch, 0.08) << name;
    EXPECT_NEAR(e.roll_deg, roll, 0.08) << name;
    EXPECT_GT(e.floor_points, 100000U) << name;
    EXPECT_TRUE(e.converged) << name;
  }
}

TEST(MountCalibrationRealData, ThePriorStaysAroundTheInitialGuess) {
  // PCL's office1 frame, a level camera. From the paper's mount (30 deg down) the base stage
  // finds the floor just inside the prior, its tight refit 30.15 deg from the guess's up:
  // re-centring the prior there would let it walk on, so it is refused; from a level guess
  // the same floor is accepted.
  const std::string path = std::string(PCL_GREENSEG_TEST_DATA_DIR) + "/pcl_office/office1.pcd";
  PCDCloud file;
  Cloud cloud;
  std::string error;
  ASSERT_TRUE(loadPCD(path, file, error)) << error;
  ASSERT_TRUE(toXYZL(file.blob, cloud, error)) << error;
  MountCalibration calibration;
  calibration.addFrame(cloud);
  MountEstimate e;
  EXPECT_FALSE(calibration.estimate(e, error));
  EXPECT_NE(error.find("from the initial guess's up"), std::string::npos) << error;
  calibration.setInitialGuess(0.7, 0.0, 0.0);
  ASSERT_TRUE(calibration.estimate(e, error)) << error;
  EXPECT_NEAR(e.pitch_deg, 0.0, 1.0);  // measured -0.105 deg, 694.3 mm
  EXPECT_NEAR(e.height_m, 0.694, 0.01);
}

// ---- the tool -----------------------------------------------------------------------------

class CalibrateTool : public ToolTest {};

TEST_F(CalibrateTool, WritesTheExtrinsicsFileOfTheRealFrame) {
  const ToolRun r = run("pcl_greenseg_calibrate",
                        {kMosd + "/learn0.pcd", "-output", path("mount.yaml"), "-height_guess",
                         "0.59", "-pitch_guess", "38.5", "-yaw", "0", "-json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(linesOf(r.out).size(), 1U);
  EXPECT_NE(r.out.find("\"height_m\":0.6"), std::string::npos) << r.out;
  Extrinsics loaded, calibrated;
  std::string error;
  ASSERT_TRUE(loadExtrinsicsFile(path("mount.yaml"), loaded, error)) << error;
  std::map<std::string, Extrinsics> table;
  ASSERT_TRUE(loadExtrinsicsTable(kMosd + "/extrinsics_calibrated.txt", table, error)) << error;
  calibrated = table.at("learn0.pcd");
  EXPECT_NEAR(loaded.translation().z(), calibrated.translation().z(), 1.5e-3);
  EXPECT_LT((loaded.linear() - calibrated.linear()).cwiseAbs().maxCoeff(), 1.5e-3);  // ~0.08 deg
}

TEST_F(CalibrateTool, TableModeWritesOneLinePerFrame) {
  fs::create_directories(dir_ / "frames");
  fs::copy_file(kMosd + "/learn0.pcd", dir_ / "frames" / "learn0.pcd");
  fs::copy_file(kFixture, dir_ / "frames" / "small.pcd");
  const ToolRun r = run("pcl_greenseg_calibrate", {"-input_dir", path("frames"), "-table",
                                                   path("table.txt"), "-pitch_guess", "38.5"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(linesOf(r.out).size(), 2U) << r.out;
  std::map<std::string, Extrinsics> table;
  std::string error;
  ASSERT_TRUE(loadExtrinsicsTable(path("table.txt"), table, error)) << error;
  ASSERT_EQ(table.size(), 2U);
  // The 160x120 fixture is learn0 subsampled: nearly the same mount.
  EXPECT_NEAR(table.at("small.pcd").translation().z(), table.at("learn0.pcd").translation().z(),
              3e-3);
}

TEST_F(CalibrateTool, BadInputsFailWithOneLineAndNoOutput) {
  const std::string data = PCL_GREENSEG_TEST_DATA_DIR;
  std::ofstream(path("text.pcd")) << "not a point cloud\n";
  const auto expectFailure = [&](std::vector<std::string> args) {
    args.insert(args.end(), {"-output", path("out.yaml")});
    const ToolRun r = run("pcl_greenseg_calibrate", args);
    EXPECT_TRUE(failedWithOneErrorLine(r)) << ::testing::PrintToString(args);
    EXPECT_FALSE(fs::exists(path("out.yaml"))) << ::testing::PrintToString(args);
  };
  expectFailure({path("missing.pcd")});
  expectFailure({path("text.pcd")});            // not a PCD
  expectFailure({kFixture, path("text.pcd")});  // one bad frame
  expectFailure({"-bag", data + "/realsense_d435/single_depth_color_640x480.bag"});  // a wall
  expectFailure({kFixture, "-pitch_guess", "-40"});  // a guess looking up: no floor in the prior
  expectFailure({kFixture, "-max_incline", "2", "-pitch_guess", "20"});  // no floor that level
  expectFailure({kFixture, "-band", "0"});
  expectFailure({kFixture, "-frames", "3"});  // -frames goes with -bag
  expectFailure({kFixture, "-pitch_guess", "abc"});
  expectFailure({kFixture, "-unknown_option", "1"});
  expectFailure({});  // no input
  // No -output at all, and table mode without its folder.
  EXPECT_TRUE(failedWithOneErrorLine(run("pcl_greenseg_calibrate", {kFixture})));
  const ToolRun table = run("pcl_greenseg_calibrate", {"-table", path("t.txt")});
  EXPECT_TRUE(failedWithOneErrorLine(table));
  EXPECT_FALSE(fs::exists(path("t.txt")));
}

}  // namespace
}  // namespace pcl_greenseg::test
