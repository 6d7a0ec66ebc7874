#pragma once

#include <cmath>
#include <string>

#include <pcl/console/print.h>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/mapping/occupancy_grid_builder.h"

namespace pcl_greenseg {

template <typename PointT>
std::string OccupancyGridBuilder<PointT>::validateSettings() const {
  std::string error = validate(geometry_);
  if (!error.empty()) return error;
  if (min_obstacle_points_ < 1) return "min_obstacle_points must be at least 1";
  if (min_ground_points_ < 1) return "min_ground_points must be at least 1";
  if (!std::isfinite(robot_height_)) return "robot_height must be finite";
  if (!(inflation_radius_ >= 0.0) || !std::isfinite(inflation_radius_))
    return "inflation_radius must be finite and >= 0";
  if (!pose_.matrix().allFinite()) return "the pose must be finite";
  return {};
}

template <typename PointT>
bool OccupancyGridBuilder<PointT>::compute(OccupancyGrid& grid) {
  const std::string error = validateSettings();
  if (!error.empty()) {
    PCL_ERROR("[pcl_greenseg::OccupancyGridBuilder::compute] %s.\n", error.c_str());
    return false;
  }
  if (!this->initCompute()) return false;
  // Every check is behind us: the grid is rebuilt in place, its buffer kept between frames.
  resetGrid(grid, geometry_);
  OccupancyGrid& result = grid;
  ground_counts_.assign(result.size(), 0);
  obstacle_counts_.assign(result.size(), 0);
  const Eigen::Isometry3f pose = pose_.cast<float>();
  for (const auto i : *this->indices_) {
    const PointT& point = (*this->input_)[i];
    const Label label = labelFromValue(point.label);
    if (label != Label::kGround && label != Label::kObstacle) continue;
    if (!std::isfinite(point.x) || !std::isfinite(point.y) || !std::isfinite(point.z)) continue;
    if (label == Label::kObstacle && !(point.z <= robot_height_)) continue;
    const Eigen::Vector3f p = pose * point.getVector3fMap();
    std::uint32_t col = 0;
    std::uint32_t row = 0;
    if (!result.cellOf(p.x(), p.y(), col, row)) continue;
    const std::size_t cell = static_cast<std::size_t>(row) * result.width + col;
    ++(label == Label::kGround ? ground_counts_ : obstacle_counts_)[cell];
  }
  const auto min_obstacle = static_cast<std::uint32_t>(min_obstacle_points_);
  const auto min_ground = static_cast<std::uint32_t>(min_ground_points_);
  for (std::size_t cell = 0; cell < result.size(); ++cell) {
    if (obstacle_counts_[cell] >= min_obstacle)
      result.data[cell] = kCellOccupied;
    else if (obstacle_counts_[cell] == 0 && ground_counts_[cell] >= min_ground)
      result.data[cell] = kCellFree;
  }
  inflate(result, inflation_radius_);
  this->deinitCompute();
  return true;
}

}  // namespace pcl_greenseg
