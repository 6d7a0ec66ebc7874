#include "pcl_greenseg/mapping/rolling_costmap.h"

#include <algorithm>
#include <cmath>

namespace pcl_greenseg {

std::string validate(const RollingCostmapSettings& s) {
  GridGeometry geometry;
  geometry.resolution = s.resolution;
  geometry.size_x = geometry.size_y = s.size;
  if (auto error = validate(geometry); !error.empty()) return error;
  if (!(s.decay_time > 0.0)) return "decay_time must be > 0 (seconds)";
  if (!(s.hit_log_odds > 0.0) || !std::isfinite(s.hit_log_odds))
    return "hit_log_odds must be finite and > 0";
  if (!(s.miss_log_odds < 0.0) || !std::isfinite(s.miss_log_odds))
    return "miss_log_odds must be finite and < 0";
  if (!(s.clamp_log_odds > 0.0) || !std::isfinite(s.clamp_log_odds))
    return "clamp_log_odds must be finite and > 0";
  if (!(s.free_thresh > 0.0 && s.free_thresh < s.occupied_thresh && s.occupied_thresh < 1.0))
    return "thresholds must satisfy 0 < free_thresh < occupied_thresh < 1";
  return {};
}

RollingCostmap::RollingCostmap(const RollingCostmapSettings& settings) : settings_(settings) {
  window_ = makeGrid(windowAround(Eigen::Isometry3d::Identity()));  // the window's size
  window_.data.clear();
}

GridGeometry RollingCostmap::windowAround(const Eigen::Isometry3d& base_in_world) const {
  GridGeometry geometry;
  geometry.resolution = settings_.resolution;
  geometry.size_x = geometry.size_y = settings_.size;
  const Eigen::Vector3d robot = base_in_world.translation();
  // Whole cells in the world: a cell is the same square of floor in every frame.
  const double r = settings_.resolution;
  geometry.origin_x = std::floor((robot.x() - 0.5 * settings_.size) / r + 0.5) * r;
  geometry.origin_y = std::floor((robot.y() - 0.5 * settings_.size) / r + 0.5) * r;
  return geometry;
}

void RollingCostmap::moveWindow(const OccupancyGrid& observation) {
  const double r = settings_.resolution;
  const auto shift_x =
      static_cast<long>(std::lround((observation.origin_x - window_.origin_x) / r));
  const auto shift_y =
      static_cast<long>(std::lround((observation.origin_y - window_.origin_y) / r));
  window_.origin_x = observation.origin_x;
  window_.origin_y = observation.origin_y;
  if (shift_x == 0 && shift_y == 0) return;
  const long width = window_.width;
  const long height = window_.height;
  std::vector<float>& moved = moved_;  // kept between frames
  moved.assign(log_odds_.size(), 0.0F);
  for (long row = 0; row < height; ++row) {
    const long old_row = row + shift_y;
    if (old_row < 0 || old_row >= height) continue;
    for (long col = 0; col < width; ++col) {
      const long old_col = col + shift_x;
      if (old_col < 0 || old_col >= width) continue;
      moved[row * width + col] = log_odds_[old_row * width + old_col];
    }
  }
  log_odds_.swap(moved);
}

bool RollingCostmap::integrate(const OccupancyGrid& observation, double timestamp,
                               std::string& error) {
  const double r = settings_.resolution;
  const double cells_x = observation.origin_x / r;
  const double cells_y = observation.origin_y / r;
  if (observation.resolution != r || observation.width != window_.width ||
      observation.height != window_.height ||
      observation.size() != static_cast<std::size_t>(window_.width) * window_.height ||
      std::abs(cells_x - std::round(cells_x)) > 1e-6 ||
      std::abs(cells_y - std::round(cells_y)) > 1e-6) {
    error = "the observation is not a window of this costmap (use windowAround())";
    return false;
  }
  if (!std::isfinite(timestamp) || (started_ && timestamp < last_timestamp_)) {
    error = "timestamps must be finite and must not decrease";
    return false;
  }
  if (!started_) {
    window_.origin_x = observation.origin_x;
    window_.origin_y = observation.origin_y;
    log_odds_.assign(observation.size(), 0.0F);
    started_ = true;
  } else {
    moveWindow(observation);
    const auto decay =
        static_cast<float>(std::exp(-(timestamp - last_timestamp_) / settings_.decay_time));
    for (auto& value : log_odds_) value *= decay;
  }
  last_timestamp_ = timestamp;
  const auto hit = static_cast<float>(settings_.hit_log_odds);
  const auto miss = static_cast<float>(settings_.miss_log_odds);
  const auto bound = static_cast<float>(settings_.clamp_log_odds);
  for (std::size_t cell = 0; cell < log_odds_.size(); ++cell) {
    const std::int8_t seen = observation.data[cell];
    if (seen == kCellUnknown) continue;
    const float updated = log_odds_[cell] + (seen == kCellOccupied ? hit : miss);
    log_odds_[cell] = std::clamp(updated, -bound, bound);
  }
  return true;
}

OccupancyGrid RollingCostmap::grid() const {
  if (!started_) return {};
  OccupancyGrid out = window_;
  out.data.assign(log_odds_.size(), kCellUnknown);
  // p > t  <=>  log-odds > log(t / (1 - t)): no exp per cell.
  const auto occupied =
      static_cast<float>(std::log(settings_.occupied_thresh / (1.0 - settings_.occupied_thresh)));
  const auto free =
      static_cast<float>(std::log(settings_.free_thresh / (1.0 - settings_.free_thresh)));
  for (std::size_t cell = 0; cell < log_odds_.size(); ++cell) {
    if (log_odds_[cell] > occupied)
      out.data[cell] = kCellOccupied;
    else if (log_odds_[cell] < free)
      out.data[cell] = kCellFree;
  }
  return out;
}

}  // namespace pcl_greenseg
