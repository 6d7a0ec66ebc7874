#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Geometry>

#include "pcl_greenseg/sim/d435_model.h"
#include "pcl_greenseg/sim/depth_renderer.h"
#include "pcl_greenseg/sim/scene_description.h"
#include "pcl_greenseg/sim/solar_scenario.h"
#include "pcl_greenseg/sim/trajectory.h"
#include "pcl_greenseg/sim/world.h"

namespace pcl_greenseg::sim {

struct SimulationOptions {
  Trajectory::Kind trajectory = Trajectory::Kind::kCorridor;
  int solar_hour = 12;  ///< 8, 10, 12, 14 (Table 1)
  std::size_t frames = 300;
  std::uint64_t seed = 1;  ///< sensor noise, artefacts, motion noise
  D435Model::Resolution resolution = D435Model::Resolution::k848x480;
  double start_time = 0.0;  ///< [s] frame i is at start_time + i / rate on the trajectory
  double rate = 10.0;       ///< [Hz]
};

/// A world, a trajectory and a D435: frame i is rendered from the camera pose
/// base_pose(start_time + i / rate) * mount, with noise seeded by (seed, i).
class Simulation {
 public:
  /// Throws std::invalid_argument on a solar hour outside Table 1.
  Simulation(const SceneDescription& scene, const SimulationOptions& options);

  double time(std::size_t index) const { return options_.start_time + index / options_.rate; }
  Eigen::Isometry3d basePose(std::size_t index) const { return trajectory_.basePose(time(index)); }
  Eigen::Isometry3d cameraPose(std::size_t index) const { return basePose(index) * mount_; }

  void renderFrame(std::size_t index, pcl::PointCloud<pcl::PointXYZL>& cloud,
                   FrameStats* stats = nullptr) const;

  /// Renders and writes every frame into `folder` (SimulationWriter); `progress` after each
  /// render. Writing overlaps the next render on a second thread; rendering is single-threaded.
  bool run(const std::string& folder, std::string& error,
           const std::function<void(std::size_t, const FrameStats&)>& progress = {}) const;

  const World& world() const { return world_; }
  const Extrinsics& mount() const { return mount_; }
  const CameraIntrinsics& intrinsics() const { return renderer_.intrinsics(); }
  const SolarScenario& solar() const { return solar_; }

 private:
  SceneDescription scene_;
  SimulationOptions options_;
  World world_;
  Trajectory trajectory_;
  Extrinsics mount_;
  SolarScenario solar_;
  DepthRenderer renderer_;
};

}  // namespace pcl_greenseg::sim
