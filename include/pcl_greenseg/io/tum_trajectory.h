#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace pcl_greenseg {

/// One line of a TUM RGB-D trajectory: the pose of a frame (base_link, or a camera) in the
/// world at `timestamp`, p_world = pose * p_frame.
struct TumPose {
  double timestamp = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/// Parses TUM trajectory text, one pose a line: "timestamp tx ty tz qx qy qz qw" (spaces or
/// tabs; '#' starts a comment; blank lines skipped). The quaternion must have a norm within
/// 1e-3 of 1 (it is then normalised: files written with few decimals stay readable) and the
/// timestamps must increase strictly. `source` names the text in errors, which are one line
/// "<source>: line N: ...". An input without any pose is an error.
bool parseTumTrajectory(const std::string& text, const std::string& source,
                        std::vector<TumPose>& out, std::string& error);

/// Reads a TUM trajectory file (readTextFile, then parseTumTrajectory).
bool loadTumTrajectory(const std::string& path, std::vector<TumPose>& out, std::string& error);

/// The text saveTumTrajectory writes: a '#' header line, then one line per pose with every
/// number in its shortest exact form, so that parseTumTrajectory reads back the same poses.
std::string formatTumTrajectory(const std::vector<TumPose>& poses);

/// Writes the trajectory atomically (temporary file and rename). Refuses, with a one-line
/// error naming the pose, non-finite numbers, rotations that are not rotations and
/// timestamps that do not increase: whatever loadTumTrajectory would reject.
bool saveTumTrajectory(const std::string& path, const std::vector<TumPose>& poses,
                       std::string& error);

}  // namespace pcl_greenseg
