#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pcl_greenseg {

/// Cell values of a navigation occupancy grid, as ROS nav_msgs/OccupancyGrid has them.
constexpr std::int8_t kCellFree = 0;
constexpr std::int8_t kCellOccupied = 100;
constexpr std::int8_t kCellUnknown = -1;

/// The most cells a grid may have: 10^8 cells of one byte are already 100 MB a frame.
constexpr double kMaxGridCells = 1e8;

/// A 2D occupancy grid in the xy plane of its frame (base_link for one frame, the world for
/// a rolling costmap). Cell (col, row) covers [origin_x + col * resolution, + resolution) x
/// [origin_y + row * resolution, + resolution); data is row-major with row 0 at origin_y,
/// the layout of nav_msgs/OccupancyGrid. Values: kCellFree, kCellOccupied, kCellUnknown.
struct OccupancyGrid {
  double resolution = 0.05;  ///< [m] cell side
  double origin_x = 0.0;     ///< [m] x of the lower-left corner of cell (0, 0)
  double origin_y = 0.0;     ///< [m] y of that corner
  std::uint32_t width = 0;   ///< cells along x
  std::uint32_t height = 0;  ///< cells along y
  std::vector<std::int8_t> data;

  std::size_t size() const { return data.size(); }
  std::int8_t at(std::uint32_t col, std::uint32_t row) const {
    return data[static_cast<std::size_t>(row) * width + col];
  }
  /// The cell holding (x, y); false outside the grid.
  bool cellOf(double x, double y, std::uint32_t& col, std::uint32_t& row) const;
  double cellCentreX(std::uint32_t col) const { return origin_x + (col + 0.5) * resolution; }
  double cellCentreY(std::uint32_t row) const { return origin_y + (row + 0.5) * resolution; }
};

/// Where a grid lies and how fine it is, before it holds anything.
struct GridGeometry {
  double resolution = 0.05;  ///< [m]
  double size_x = 10.0;      ///< [m] extent along x
  double size_y = 10.0;      ///< [m] extent along y
  double origin_x = -5.0;    ///< [m] lower-left corner
  double origin_y = -5.0;    ///< [m]
};

/// Empty string when the geometry is usable, else one line naming the offending value:
/// a resolution <= 0 or not finite, an extent <= 0 or not finite, a non-finite origin, more
/// than kMaxGridCells cells.
std::string validate(const GridGeometry& geometry);

/// An all-unknown grid of that geometry (ceil(size / resolution) cells a side). The
/// geometry must be valid.
OccupancyGrid makeGrid(const GridGeometry& geometry);

/// The same into `grid`, reusing its buffer: no allocation frame after frame.
void resetGrid(OccupancyGrid& grid, const GridGeometry& geometry);

/// Marks every cell whose centre lies within `radius` of an occupied cell's centre occupied
/// (the robot's footprint swept around each obstacle). radius <= 0 leaves the grid as it is.
void inflate(OccupancyGrid& grid, double radius);

}  // namespace pcl_greenseg
