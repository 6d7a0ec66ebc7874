#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <pcl/pcl_base.h>
#include <pcl/point_types.h>
#include <Eigen/Geometry>

#include "pcl_greenseg/mapping/occupancy_grid.h"

namespace pcl_greenseg {

/// Turns a labelled cloud in base_link into the 2D grid a planner drives on (the paper's
/// Sec. 5 future work). A cell is
///   - occupied when it holds at least min_obstacle_points obstacle points no higher than
///     robot_height: `above` passes over the robot and `noise` is never an obstacle;
///   - free when it holds at least min_ground_points ground points and no such obstacle
///     point (one obstacle point below the threshold makes the cell unknown, not free: a
///     planner may drive through free cells);
///   - unknown otherwise.
/// setPose() maps the points into another frame first (the world, for RollingCostmap);
/// robot_height is always tested on the base_link z. Then the occupied cells are inflated by
/// inflation_radius (0 = none).
template <typename PointT>
class OccupancyGridBuilder : public pcl::PCLBase<PointT> {
 public:
  OccupancyGridBuilder() = default;

  void setGeometry(const GridGeometry& geometry) { geometry_ = geometry; }
  const GridGeometry& getGeometry() const { return geometry_; }
  void setMinObstaclePoints(int points) { min_obstacle_points_ = points; }
  void setMinGroundPoints(int points) { min_ground_points_ = points; }
  /// [m] H_robot: obstacle points higher than this (base_link z) do not block the cell.
  void setRobotHeight(double height) { robot_height_ = height; }
  /// [m] occupied cells grow by this radius (the robot's), 0 = no inflation.
  void setInflationRadius(double radius) { inflation_radius_ = radius; }
  /// base_link in the grid's frame: p_grid = pose * p_base_link.
  void setPose(const Eigen::Isometry3d& base_in_grid) { pose_ = base_in_grid; }

  /// Empty when the settings are usable, else one line naming the offending one.
  std::string validateSettings() const;

  /// Builds the grid of the input (indices respected). False, with the grid untouched and a
  /// PCL_ERROR, when validateSettings() fails or there is no input.
  bool compute(OccupancyGrid& grid);

 private:
  GridGeometry geometry_;
  int min_obstacle_points_ = 3;
  int min_ground_points_ = 1;
  double robot_height_ = 0.5;
  double inflation_radius_ = 0.0;
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  std::vector<std::uint32_t> ground_counts_;
  std::vector<std::uint32_t> obstacle_counts_;
};

}  // namespace pcl_greenseg
