#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pcl_greenseg/mapping/occupancy_grid.h"

namespace pcl_greenseg {

/// How a RollingCostmap weighs and forgets evidence.
struct RollingCostmapSettings {
  double resolution = 0.05;  ///< [m] cell side
  double size = 10.0;        ///< [m] side of the square window centred on the robot
  /// [s] e-folding time of a cell's evidence: log-odds decay towards 0 (unknown) as
  /// exp(-dt / decay_time), so that an obstacle that moved away clears even where no later
  /// frame sees the floor under it. <= 0 is refused; a very large value keeps everything.
  double decay_time = 2.0;
  double hit_log_odds = 0.85;     ///< added by a frame that sees the cell occupied (p = 0.70)
  double miss_log_odds = -0.5;    ///< added by a frame that sees it free (p = 0.38): free after 3
  double clamp_log_odds = 3.5;    ///< |log-odds| bound: how long the past can outvote a frame
  double occupied_thresh = 0.65;  ///< p above which a cell is occupied (map_server's meaning)
  double free_thresh = 0.196;     ///< p below which it is free (map_saver's default)
};

/// Empty when usable, else one line naming the offending setting.
std::string validate(const RollingCostmapSettings& settings);

/// A local costmap that follows the robot through a sequence, in the world frame of the
/// poses: each frame's OccupancyGrid (built in the world with OccupancyGridBuilder::setPose
/// on windowAround()) adds log-odds evidence to its cells, and all evidence decays with the
/// time since the last frame, as a navigation stack's obstacle layer marks and clears. The
/// window moves in whole cells, so a cell keeps its evidence while it stays in view of the
/// window; cells that leave it are forgotten.
class RollingCostmap {
 public:
  /// The settings must be valid (validate()).
  explicit RollingCostmap(const RollingCostmapSettings& settings);

  /// The window, cell-aligned in the world, centred (to a cell) on the robot at base_in_world.
  GridGeometry windowAround(const Eigen::Isometry3d& base_in_world) const;

  /// Adds one frame. `observation` must have the geometry of windowAround() for this frame's
  /// pose and `timestamp` [s] must not be earlier than the last one; false with a one-line
  /// `error` otherwise, the map unchanged.
  bool integrate(const OccupancyGrid& observation, double timestamp, std::string& error);

  /// The map thresholded as map_server reads it: occupied when p > occupied_thresh, free when
  /// p < free_thresh, unknown otherwise (and before the first frame: an empty grid).
  OccupancyGrid grid() const;

  /// Per-cell log-odds of the current window, row-major like grid().
  const std::vector<float>& logOdds() const { return log_odds_; }

 private:
  void moveWindow(const OccupancyGrid& observation);

  RollingCostmapSettings settings_;
  OccupancyGrid window_;  ///< geometry of the current window (its data unused, left empty)
  std::vector<float> log_odds_;
  std::vector<float> moved_;  ///< moveWindow's scratch
  double last_timestamp_ = 0.0;
  bool started_ = false;
};

}  // namespace pcl_greenseg
