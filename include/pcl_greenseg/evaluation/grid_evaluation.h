#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "pcl_greenseg/mapping/occupancy_grid.h"

namespace pcl_greenseg {

/// Scores of a predicted occupancy grid against the grid of the exact labels, where the
/// robot drives: the paper's per-point IoU flatters a method that gets the ground right and
/// misses a hose; these count the cells a planner would get wrong.
class GridEvaluation {
 public:
  /// Ranges [m] (cell centre to the robot, in the grid's xy plane) of the "called free" counts.
  static constexpr std::array<double, 3> kRanges = {1.0, 2.0, 3.0};

  /// Adds one frame. The grids must have the same geometry (false with a one-line `error`,
  /// nothing added, otherwise); the robot is at (robot_x, robot_y) in the grids' frame.
  bool add(const OccupancyGrid& predicted, const OccupancyGrid& truth, double robot_x,
           double robot_y, std::string& error);

  std::uint64_t truthOccupied() const { return truth_occupied_; }
  std::uint64_t predictedOccupied() const { return predicted_occupied_; }
  std::uint64_t bothOccupied() const { return both_occupied_; }
  /// Truth occupied cells predicted free within kRanges[k]: cells the robot would drive into.
  std::uint64_t calledFree(std::size_t range) const { return called_free_[range]; }
  /// Truth occupied cells within kRanges[k].
  std::uint64_t truthOccupiedWithin(std::size_t range) const { return occupied_within_[range]; }
  std::uint64_t frames() const { return frames_; }

  double occupiedRecall() const;     ///< both / truth occupied (NaN when none)
  double occupiedPrecision() const;  ///< both / predicted occupied (NaN when none)

  /// "occupied recall R precision P; obstacle cells called free within 1/2/3 m: a/b/c of
  /// n1/n2/n3 truth occupied".
  std::string summary() const;

 private:
  std::uint64_t truth_occupied_ = 0;
  std::uint64_t predicted_occupied_ = 0;
  std::uint64_t both_occupied_ = 0;
  std::array<std::uint64_t, 3> called_free_{};
  std::array<std::uint64_t, 3> occupied_within_{};
  std::uint64_t frames_ = 0;
};

}  // namespace pcl_greenseg
