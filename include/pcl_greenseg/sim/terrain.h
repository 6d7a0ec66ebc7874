#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "pcl_greenseg/sim/scene_description.h"

namespace pcl_greenseg::sim {

/// The floor: a sloped base plane z = slope_x x + slope_y y, plus per material a level offset
/// and value-noise roughness, sampled once into a height grid (bilinear between samples).
/// Material zones have abrupt boundaries: a sample takes the material of its own position.
class Terrain {
 public:
  /// Material of a floor position (the layout's zones).
  using Zones = std::function<Material(double x, double y)>;

  /// Grid over [x0, x1] x [y0, y1]; outside it the height is base + offset of the zone.
  Terrain(const SceneDescription& scene, Zones zones, double x0, double x1, double y0, double y1);

  double baseHeight(double x, double y) const { return slope_x_ * x + slope_y_ * y; }
  /// Base plane + offset + roughness.
  double height(double x, double y) const;
  Material material(double x, double y) const { return zones_(x, y); }
  /// Upward unit normal of the base plane.
  Eigen::Vector3d baseNormal() const;

  /// First crossing of origin + t direction (t > 0, t <= t_max) into the floor; false if none.
  /// Flat terrain (no roughness, no offsets) is intersected exactly; otherwise the ray is
  /// marched two grid cells at a time inside the band the relief can reach, crossing 8 x 8
  /// cell blocks whose highest sample it passes above in one step, and refined by the Illinois
  /// method: the hit lies on the bilinear surface within 10 um. A bump narrower than two cells
  /// may be passed through; the ray then ends on the surface behind it, still exactly ground.
  bool intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max,
                 double& t) const;

 private:
  double relief(double x, double y) const;  ///< height - baseHeight

  double slope_x_, slope_y_;
  Zones zones_;
  std::array<MaterialModel, kNumMaterials> materials_;
  double x0_, y0_, cell_, inv_cell_;
  int nx_ = 0, ny_ = 0;
  std::vector<float> grid_;  ///< relief samples, row-major in y
  static constexpr int kBlock = 8;
  int bx_ = 0, by_ = 0;
  std::vector<float> block_lo_, block_hi_;  ///< relief bounds of each kBlock^2 block
  double relief_lo_ = 0.0, relief_hi_ = 0.0;
  bool flat_ = true;
};

}  // namespace pcl_greenseg::sim
