#pragma once

#include "pcl_greenseg/sim/scene_description.h"

namespace pcl_greenseg::sim {

/// Where things are in the world frame (x east along the corridor, y north, corridor centre
/// line y = 0). Crop row k (k = 0..aisles_per_side) has its plant line at x = k * pitch;
/// aisle k lies between rows k and k + 1, on both sides of the corridor. Rows start `headland`
/// after the corridor edge and run north_length (+y) or south_length (-y).
struct GreenhouseLayout {
  explicit GreenhouseLayout(const SceneDescription& scene) : s(scene) {}

  double pitch() const { return s.aisle_width + s.row_width; }
  double rowX(int k) const { return k * pitch(); }
  double aisleX(int k) const { return (k + 0.5) * pitch(); }
  double corridorEdge() const { return 0.5 * s.corridor_width; }
  /// |y| where the plants of a side begin and end.
  double rowStart() const { return corridorEdge() + s.headland; }
  double rowEnd(bool north) const { return rowStart() + (north ? s.north_length : s.south_length); }
  double xMin() const { return -0.5 * s.row_width; }
  double xMax() const { return rowX(s.aisles_per_side) + 0.5 * s.row_width; }

  /// The floor zones: corridor and surroundings floor_material, rows soil, aisle k of a side
  /// aisle_materials[(k + side) % n] (side 0 north, 1 south), headland as its aisle.
  Material material(double x, double y) const;

  SceneDescription s;  // a copy: the terrain keeps its zones for the life of the world
};

}  // namespace pcl_greenseg::sim
