#include "tool_inputs.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>

namespace pcl_greenseg::tools {

bool loadFrame(const std::string& path, Frame& frame, std::string& error, bool verbose) {
  const auto start = std::chrono::steady_clock::now();
  if (!loadPCD(path, frame.pcd, error)) return false;
  if (!toXYZL(frame.pcd.blob, *frame.cloud, error)) {
    error = path + ": " + error;
    return false;
  }
  frame.cloud->sensor_origin_ = frame.pcd.sensor_origin;
  frame.cloud->sensor_orientation_ = frame.pcd.sensor_orientation;
  frame.load_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (verbose) {
    std::fprintf(stderr, "Loading %s [done, %.0f ms : %zu points]\n", path.c_str(), frame.load_ms,
                 frame.cloud->size());
  }
  return true;
}

std::optional<Eigen::Isometry3f> viewpointPose(const PCDCloud& pcd) {
  const bool identity =
      pcd.sensor_origin.head<3>().isZero() &&
      pcd.sensor_orientation.coeffs().isApprox(Eigen::Quaternionf::Identity().coeffs());
  if (identity) return std::nullopt;
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.linear() = pcd.sensor_orientation.normalized().toRotationMatrix();
  pose.translation() = pcd.sensor_origin.head<3>();
  return pose;
}

bool listPCDFiles(const std::string& folder, std::vector<std::string>& files, std::string& error) {
  files.clear();
  std::error_code code;
  if (!std::filesystem::is_directory(folder, code)) {
    error = folder + ": not a readable folder";
    return false;
  }
  for (std::filesystem::directory_iterator it(folder, code), end; !code && it != end;
       it.increment(code)) {
    if (it->path().extension() == ".pcd" && it->is_regular_file(code))
      files.push_back(it->path().string());
  }
  if (code) {
    error = folder + ": " + code.message();
    return false;
  }
  std::sort(files.begin(), files.end());
  return true;
}

void setFramePose(GreenSegPipeline& pipeline, const Frame& frame,
                  const std::optional<Extrinsics>& extrinsics) {
  pipeline.clearExtrinsics();  // a batch reuses one pipeline: no pose from the last frame
  pipeline.clearCameraPose();
  if (extrinsics) {
    pipeline.setExtrinsics(extrinsics->cast<float>());
    return;
  }
  // A cloud already in base_link, as this project's tools write it: camera in VIEWPOINT.
  if (const auto pose = viewpointPose(frame.pcd)) pipeline.setCameraPose(*pose);
}

}  // namespace pcl_greenseg::tools
