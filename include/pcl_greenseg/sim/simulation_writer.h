#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Geometry>

#include "pcl_greenseg/io/camera_intrinsics.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/sim/scene_description.h"

namespace pcl_greenseg::sim {

/// Writes the output folder of docs/simulator.md: frame_%06d.pcd (binary compressed,
/// atomic), trajectory.txt and base_trajectory.txt (TUM), intrinsics.json, extrinsics.yaml,
/// scene.yaml. Every file goes through a temporary file and rename; the two trajectories are
/// written by finish(), so a folder with them is complete.
class SimulationWriter {
 public:
  /// Creates the folder and writes intrinsics.json, extrinsics.yaml and scene.yaml.
  bool open(const std::string& folder, const SceneDescription& scene,
            const CameraIntrinsics& intrinsics, const Extrinsics& mount, std::string& error);
  /// `camera_pose` (optical -> world) and `base_pose` (base_link -> world) at `timestamp`.
  bool writeFrame(std::size_t index, double timestamp, const pcl::PointCloud<pcl::PointXYZL>& cloud,
                  const Eigen::Isometry3d& camera_pose, const Eigen::Isometry3d& base_pose,
                  std::string& error);
  bool finish(std::string& error);

  static std::string frameName(std::size_t index);  ///< "frame_000042.pcd"
  /// "timestamp tx ty tz qx qy qz qw", 9 significant digits, qw >= 0.
  static std::string tumLine(double timestamp, const Eigen::Isometry3d& pose);

 private:
  std::string folder_;
  std::string camera_lines_, base_lines_;
  std::vector<char> soa_, compressed_;  ///< per-frame buffers, reused
};

}  // namespace pcl_greenseg::sim
