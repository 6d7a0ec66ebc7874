#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/sim/primitive.h"
#include "pcl_greenseg/sim/terrain.h"

namespace pcl_greenseg::sim {

/// What a ray hit, with its exact truth.
struct RayHit {
  enum class Kind { kNone, kTerrain, kPrimitive };
  Kind kind = Kind::kNone;
  double t = 0.0;      ///< along the unit direction
  int primitive = -1;  ///< index into World::primitives() for kPrimitive
  Label label = Label::kUnknown;
};

/// The terrain and the solid elements, with a uniform 2D grid over the primitives' xy bounds
/// (the greenhouse is wide and low: a column of cells per xy holds everything above it). A ray
/// is marched through the terrain first; its xy footprint up to that hit is then walked cell
/// by cell (Amanatides-Woo), stopping once a hit is nearer than the next cell.
class World {
 public:
  World(std::shared_ptr<const Terrain> terrain, std::vector<Primitive> primitives,
        double robot_height, double cell = 0.25);

  /// Nearest hit within t_max; `direction` of unit length. Not thread-safe (a mailbox per
  /// world avoids testing a primitive twice); use one World per thread.
  RayHit cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max) const;

  /// The truth of a solid element at `point`: its class's rule; auto = obstacle when the
  /// point's height above the local terrain is <= robot_height, else above.
  Label truthOf(const Primitive& primitive, const Eigen::Vector3d& point) const;

  const Terrain& terrain() const { return *terrain_; }
  const std::vector<Primitive>& primitives() const { return primitives_; }
  /// Per element class: truth rule (set by the builder from the scene), default auto.
  void setTruthRules(const std::array<ElementModel, kNumElementClasses>& elements) {
    elements_ = elements;
  }
  const ElementModel& elementModel(ElementClass element) const {
    return elements_[static_cast<int>(element)];
  }

 private:
  std::shared_ptr<const Terrain> terrain_;
  std::vector<Primitive> primitives_;
  double robot_height_;
  std::array<ElementModel, kNumElementClasses> elements_{};
  double cell_, x0_ = 0.0, y0_ = 0.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> cell_start_;  ///< CSR: cell c holds cell_items_[start[c], start[c+1])
  std::vector<std::uint32_t> cell_items_;
  mutable std::vector<std::uint32_t> mailbox_;
  mutable std::uint32_t ray_id_ = 0;
};

}  // namespace pcl_greenseg::sim
