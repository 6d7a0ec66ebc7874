#include "pcl_greenseg/mapping/occupancy_grid.h"

#include <cmath>
#include <utility>

namespace pcl_greenseg {

bool OccupancyGrid::cellOf(double x, double y, std::uint32_t& col, std::uint32_t& row) const {
  const double fx = (x - origin_x) / resolution;
  const double fy = (y - origin_y) / resolution;
  // Negated comparisons: NaN lies outside every grid.
  if (!(fx >= 0.0 && fx < width && fy >= 0.0 && fy < height)) return false;
  col = static_cast<std::uint32_t>(fx);
  row = static_cast<std::uint32_t>(fy);
  return true;
}

namespace {

/// Cells along one side: the extent rounded up, without the float noise of 10 / 0.05.
double cellsAlong(double extent, double resolution) {
  return std::ceil(extent / resolution - 1e-9);
}

}  // namespace

std::string validate(const GridGeometry& geometry) {
  if (!(geometry.resolution > 0.0) || !std::isfinite(geometry.resolution))
    return "grid resolution must be a finite number > 0";
  if (!(geometry.size_x > 0.0) || !std::isfinite(geometry.size_x) || !(geometry.size_y > 0.0) ||
      !std::isfinite(geometry.size_y))
    return "grid extent must be finite and > 0 along x and y";
  if (!std::isfinite(geometry.origin_x) || !std::isfinite(geometry.origin_y))
    return "grid origin must be finite";
  const double cols = cellsAlong(geometry.size_x, geometry.resolution);
  const double rows = cellsAlong(geometry.size_y, geometry.resolution);
  if (!(cols * rows <= kMaxGridCells))
    return "grid of " + std::to_string(cols) + " x " + std::to_string(rows) +
           " cells exceeds the limit of 1e8 cells";
  return {};
}

OccupancyGrid makeGrid(const GridGeometry& geometry) {
  OccupancyGrid grid;
  resetGrid(grid, geometry);
  return grid;
}

void resetGrid(OccupancyGrid& grid, const GridGeometry& geometry) {
  grid.resolution = geometry.resolution;
  grid.origin_x = geometry.origin_x;
  grid.origin_y = geometry.origin_y;
  grid.width = static_cast<std::uint32_t>(cellsAlong(geometry.size_x, geometry.resolution));
  grid.height = static_cast<std::uint32_t>(cellsAlong(geometry.size_y, geometry.resolution));
  grid.data.assign(static_cast<std::size_t>(grid.width) * grid.height, kCellUnknown);
}

void inflate(OccupancyGrid& grid, double radius) {
  if (!(radius > 0.0) || grid.data.empty()) return;
  const auto reach = static_cast<int>(std::floor(radius / grid.resolution + 1e-9));
  const double reach_squared = (radius / grid.resolution) * (radius / grid.resolution) + 1e-9;
  std::vector<std::pair<int, int>> disc;
  for (int dr = -reach; dr <= reach; ++dr)
    for (int dc = -reach; dc <= reach; ++dc)
      if (dc * dc + dr * dr <= reach_squared && (dc != 0 || dr != 0)) disc.emplace_back(dc, dr);
  const std::vector<std::int8_t> before = grid.data;
  const auto width = static_cast<int>(grid.width);
  const auto height = static_cast<int>(grid.height);
  for (int row = 0; row < height; ++row)
    for (int col = 0; col < width; ++col) {
      if (before[static_cast<std::size_t>(row) * width + col] != kCellOccupied) continue;
      for (const auto& [dc, dr] : disc) {
        const int c = col + dc;
        const int r = row + dr;
        if (c >= 0 && c < width && r >= 0 && r < height)
          grid.data[static_cast<std::size_t>(r) * width + c] = kCellOccupied;
      }
    }
}

}  // namespace pcl_greenseg
