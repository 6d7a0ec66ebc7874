#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "pcl_greenseg/io/tum_trajectory.h"
#include "temp_folder.h"

using pcl_greenseg::formatTumTrajectory;
using pcl_greenseg::loadTumTrajectory;
using pcl_greenseg::parseTumTrajectory;
using pcl_greenseg::saveTumTrajectory;
using pcl_greenseg::TumPose;

namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TumPose makePose(double timestamp, const Eigen::Vector3d& t, double yaw, double pitch) {
  TumPose pose;
  pose.timestamp = timestamp;
  pose.pose.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                        Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                           .toRotationMatrix();
  pose.pose.translation() = t;
  return pose;
}

/// parseTumTrajectory must fail on `text` with one line naming the source and `part`.
void expectError(const std::string& text, const std::string& part) {
  std::vector<TumPose> poses;
  std::string error;
  EXPECT_FALSE(parseTumTrajectory(text, "traj.txt", poses, error)) << text;
  EXPECT_TRUE(contains(error, "traj.txt")) << error;
  EXPECT_TRUE(contains(error, part)) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  EXPECT_TRUE(poses.empty());
}

class TumFiles : public pcl_greenseg::test::TempFolderTest {};

}  // namespace

TEST(TumTrajectory, ParsesPosesCommentsAndBlankLines) {
  // qz = qw = sqrt(1/2): a quarter turn about z; the second line is unrotated.
  const std::string text =
      "# ground truth\n"
      "\n"
      "1.5 1 2 3 0 0 0.7071067811865476 0.7071067811865476  # turned\n"
      "\t1.6\t-0.5 0 0.25 0 0 0 1\n";
  std::vector<TumPose> poses;
  std::string error;
  ASSERT_TRUE(parseTumTrajectory(text, "traj.txt", poses, error)) << error;
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].timestamp, 1.5);
  EXPECT_EQ(poses[1].timestamp, 1.6);
  EXPECT_TRUE(poses[0].pose.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  // Base x maps to world y under the quarter turn: p_world = pose * p_frame.
  const Eigen::Vector3d x_in_world = poses[0].pose * Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR(x_in_world.x(), 1.0, 1e-12);
  EXPECT_NEAR(x_in_world.y(), 3.0, 1e-12);
  EXPECT_NEAR(x_in_world.z(), 3.0, 1e-12);
  EXPECT_TRUE(poses[1].pose.linear().isIdentity(0.0));
  EXPECT_EQ(poses[1].pose.translation(), Eigen::Vector3d(-0.5, 0, 0.25));
}

TEST(TumTrajectory, NormalisesQuaternionsWrittenWithFewDecimals) {
  std::vector<TumPose> poses;
  std::string error;
  ASSERT_TRUE(parseTumTrajectory("0 0 0 0 0 0 0.7071 0.7071\n", "t", poses, error)) << error;
  const Eigen::Matrix3d r = poses[0].pose.linear();
  EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
}

TEST(TumTrajectory, ErrorsNameTheLine) {
  expectError("", "no poses");
  expectError("# only a comment\n\n", "no poses");
  expectError("0 0 0 0 0 0 0 1\n1 0 0 0 0 0 1\n", "line 2: expected 8 numbers");
  expectError("0 0 0 0 0 0 0 1 9\n",
              "line 1: expected 8 numbers (timestamp tx ty tz qx qy qz qw), got 9 fields");
  expectError("# c\n0 0 0 abc 0 0 0 1\n", "line 2: tz ('abc') is not a finite number");
  expectError("0 0 0 0 0 0 0 nan\n", "line 1: qw ('nan')");
  expectError("0 0 0 0 0 0 0 0\n", "line 1: the quaternion (qx qy qz qw) has norm 0");
  expectError("0 0 0 0 0 0 0 1.01\n", "norm 1.01");
  expectError("1 0 0 0 0 0 0 1\n\n1 0 0 0 0 0 0 1\n",
              "line 3: timestamp 1 does not increase (line 1");
  expectError("2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n", "line 2: timestamp 1 does not increase");
}

TEST_F(TumFiles, RoundTripIsExact) {
  std::vector<TumPose> poses = {
      makePose(1700000000.123456, Eigen::Vector3d(0.1, -2.5, 0.3), 0.3, 0.0),
      makePose(1700000000.223456, Eigen::Vector3d(1e-9, 7.0, -0.001), -2.9, 0.4),
      makePose(1700000001.0, Eigen::Vector3d(0, 0, 0), 3.14159, -1.2),
  };
  std::string error;
  const std::string file = path("trajectory.txt");
  ASSERT_TRUE(saveTumTrajectory(file, poses, error)) << error;
  std::vector<TumPose> read;
  ASSERT_TRUE(loadTumTrajectory(file, read, error)) << error;
  ASSERT_EQ(read.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(read[i].timestamp, poses[i].timestamp);
    EXPECT_EQ(read[i].pose.translation(), poses[i].pose.translation());
    EXPECT_LT((read[i].pose.linear() - poses[i].pose.linear()).cwiseAbs().maxCoeff(), 1e-15);
  }
  // A rotation goes through its quaternion: exact to the last bit or two, never more.
  std::vector<TumPose> again;
  ASSERT_TRUE(parseTumTrajectory(formatTumTrajectory(read), "again", again, error)) << error;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_LT((again[i].pose.linear() - poses[i].pose.linear()).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST_F(TumFiles, WriterRefusesWhatTheReaderWouldReject) {
  std::string error;
  const std::string file = path("bad.txt");
  EXPECT_FALSE(saveTumTrajectory(file, {}, error));
  EXPECT_TRUE(contains(error, "no poses")) << error;

  std::vector<TumPose> poses = {makePose(1, Eigen::Vector3d::Zero(), 0, 0),
                                makePose(1, Eigen::Vector3d::Zero(), 0, 0)};
  EXPECT_FALSE(saveTumTrajectory(file, poses, error));
  EXPECT_TRUE(contains(error, "pose 1: timestamp 1.0 does not increase")) << error;

  poses[1].timestamp = 2;
  poses[1].pose.linear() *= 2.0;
  EXPECT_FALSE(saveTumTrajectory(file, poses, error));
  EXPECT_TRUE(contains(error, "pose 1: the rotation is not orthonormal")) << error;

  poses[1].pose.linear().setIdentity();
  poses[1].pose.translation().x() = std::nan("");
  EXPECT_FALSE(saveTumTrajectory(file, poses, error));
  EXPECT_TRUE(contains(error, "pose 1: the timestamp or translation is not finite")) << error;
  EXPECT_FALSE(std::filesystem::exists(file));
}

TEST_F(TumFiles, MissingFileIsOneLine) {
  std::vector<TumPose> poses;
  std::string error;
  EXPECT_FALSE(loadTumTrajectory(path("none.txt"), poses, error));
  EXPECT_TRUE(contains(error, "none.txt")) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos);
}
