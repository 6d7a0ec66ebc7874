#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "pcl_greenseg/sim/scene_description.h"

namespace pcl_greenseg::sim {

/// One solid element of the world. Three shapes cover the greenhouse:
/// - kBox: axis-aligned, a = min corner, b = max corner (user boxes, residue);
/// - kCapsule: segment a-b swept by `radius` (posts, stems, hoses, pipes, cables, roof-arc
///   pieces: the rounded ends join the pieces of an arc without gaps);
/// - kEllipsoid: centre a, semi-axes b (leaf clusters), optionally porous.
struct Primitive {
  enum class Shape { kBox, kCapsule, kEllipsoid };
  Shape shape = Shape::kBox;
  ElementClass element = ElementClass::kBox;
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  double radius = 0.0;
  Eigen::Vector3d inverse_axes = Eigen::Vector3d::Zero();  ///< ellipsoid: 1 / b
  /// Share of rays passing an ellipsoid. Which rays pass is fixed in space (a hash of the
  /// entry point on a 4 cm lattice), so the same gap is seen from every frame.
  double porosity = 0.0;
  std::uint32_t id = 0;  ///< index in the world, seeds the porosity hash

  static Primitive box(ElementClass element, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
  static Primitive capsule(ElementClass element, const Eigen::Vector3d& p0,
                           const Eigen::Vector3d& p1, double radius);
  static Primitive ellipsoid(ElementClass element, const Eigen::Vector3d& centre,
                             const Eigen::Vector3d& semi_axes, double porosity = 0.0);

  Eigen::Vector3d boundsMin() const;
  Eigen::Vector3d boundsMax() const;

  /// Nearest entry t in (0, t_max) of origin + t direction (direction of unit length);
  /// false when the ray misses (or passes a porous ellipsoid).
  bool intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max,
                 double& t) const;
};

}  // namespace pcl_greenseg::sim
