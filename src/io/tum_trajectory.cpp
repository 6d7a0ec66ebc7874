#include "pcl_greenseg/io/tum_trajectory.h"

#include <cmath>
#include <exception>
#include <sstream>

#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/parameters_io.h"
#include "pcl_greenseg/io/pcd_io.h"

namespace pcl_greenseg {

namespace {

constexpr std::size_t kFields = 8;  // timestamp tx ty tz qx qy qz qw
constexpr double kQuaternionNormTolerance = 1e-3;
const char* const kFieldNames[kFields] = {"timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};

}  // namespace

bool parseTumTrajectory(const std::string& text, const std::string& source,
                        std::vector<TumPose>& out, std::string& error) {
  std::vector<TumPose> poses;
  std::istringstream lines(text);
  int number = 0;
  int previous_line = 0;
  for (std::string line; std::getline(lines, line);) {
    ++number;
    const std::string where = source + ": line " + std::to_string(number) + ": ";
    std::istringstream words(line.substr(0, line.find('#')));
    std::vector<std::string> fields;
    for (std::string word; words >> word;) fields.push_back(word);
    if (fields.empty()) continue;
    if (fields.size() != kFields) {
      error = where + "expected 8 numbers (timestamp tx ty tz qx qy qz qw), got " +
              std::to_string(fields.size()) + " fields";
      return false;
    }
    double v[kFields];
    for (std::size_t i = 0; i < kFields; ++i) {
      if (!parseNumber(fields[i], v[i])) {
        error = where + kFieldNames[i] + " ('" + fields[i] + "') is not a finite number";
        return false;
      }
    }
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    const double norm = q.norm();
    if (!(std::abs(norm - 1.0) <= kQuaternionNormTolerance)) {
      std::ostringstream message;
      message << where << "the quaternion (qx qy qz qw) has norm " << norm << ", not 1";
      error = message.str();
      return false;
    }
    if (!poses.empty() && !(v[0] > poses.back().timestamp)) {
      error = where + "timestamp " + fields[0] + " does not increase (line " +
              std::to_string(previous_line) + " has " + formatNumber(poses.back().timestamp) + ")";
      return false;
    }
    TumPose pose;
    pose.timestamp = v[0];
    pose.pose.setIdentity();
    pose.pose.linear() = q.normalized().toRotationMatrix();
    pose.pose.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    poses.push_back(pose);
    previous_line = number;
  }
  if (poses.empty()) {
    error = source + ": the trajectory has no poses";
    return false;
  }
  out = std::move(poses);
  return true;
}

bool loadTumTrajectory(const std::string& path, std::vector<TumPose>& out, std::string& error) {
  try {
    std::string text;
    if (!readTextFile(path, text, error)) return false;
    return parseTumTrajectory(text, path, out, error);
  } catch (const std::exception& e) {
    error = path + ": cannot read the trajectory: " + e.what();
    return false;
  }
}

std::string formatTumTrajectory(const std::vector<TumPose>& poses) {
  std::string text = "# timestamp tx ty tz qx qy qz qw\n";
  for (const TumPose& pose : poses) {
    const Eigen::Quaterniond q(pose.pose.linear());
    const Eigen::Vector3d& t = pose.pose.translation();
    const double v[kFields] = {pose.timestamp, t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
    for (std::size_t i = 0; i < kFields; ++i) {
      text += formatNumber(v[i]);
      text += i + 1 < kFields ? ' ' : '\n';
    }
  }
  return text;
}

bool saveTumTrajectory(const std::string& path, const std::vector<TumPose>& poses,
                       std::string& error) {
  if (poses.empty()) {
    error = path + ": the trajectory has no poses";
    return false;
  }
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const std::string where = path + ": pose " + std::to_string(i) + ": ";
    const std::string invalid = validateRotation(poses[i].pose.linear());
    if (!invalid.empty()) {
      error = where + invalid;
      return false;
    }
    if (!std::isfinite(poses[i].timestamp) || !poses[i].pose.translation().allFinite()) {
      error = where + "the timestamp or translation is not finite";
      return false;
    }
    if (i > 0 && !(poses[i].timestamp > poses[i - 1].timestamp)) {
      error = where + "timestamp " + formatNumber(poses[i].timestamp) + " does not increase";
      return false;
    }
  }
  return writeTextFileAtomic(path, formatTumTrajectory(poses), error);
}

}  // namespace pcl_greenseg
