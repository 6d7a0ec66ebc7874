#include "pcl_greenseg/sim/world.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl_greenseg::sim {

World::World(std::shared_ptr<const Terrain> terrain, std::vector<Primitive> primitives,
             double robot_height, double cell)
    : terrain_(std::move(terrain)),
      primitives_(std::move(primitives)),
      robot_height_(robot_height),
      cell_(cell) {
  for (std::size_t i = 0; i < primitives_.size(); ++i)
    primitives_[i].id = static_cast<std::uint32_t>(i);
  mailbox_.assign(primitives_.size(), 0);
  if (primitives_.empty()) return;
  Eigen::Vector3d lo = primitives_[0].boundsMin(), hi = primitives_[0].boundsMax();
  for (const Primitive& p : primitives_) {
    lo = lo.cwiseMin(p.boundsMin());
    hi = hi.cwiseMax(p.boundsMax());
  }
  x0_ = lo.x();
  y0_ = lo.y();
  nx_ = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / cell_)));
  auto range = [&](const Primitive& p, int& i0, int& i1, int& j0, int& j1) {
    i0 = std::clamp(static_cast<int>((p.boundsMin().x() - x0_) / cell_), 0, nx_ - 1);
    i1 = std::clamp(static_cast<int>((p.boundsMax().x() - x0_) / cell_), 0, nx_ - 1);
    j0 = std::clamp(static_cast<int>((p.boundsMin().y() - y0_) / cell_), 0, ny_ - 1);
    j1 = std::clamp(static_cast<int>((p.boundsMax().y() - y0_) / cell_), 0, ny_ - 1);
  };
  std::vector<std::uint32_t> count(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (const Primitive& p : primitives_) {
    int i0, i1, j0, j1;
    range(p, i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) ++count[static_cast<std::size_t>(j) * nx_ + i + 1];
  }
  for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
  cell_start_ = count;
  cell_items_.resize(count.back());
  for (const Primitive& p : primitives_) {
    int i0, i1, j0, j1;
    range(p, i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        cell_items_[count[static_cast<std::size_t>(j) * nx_ + i]++] = p.id;
  }
}

Label World::truthOf(const Primitive& primitive, const Eigen::Vector3d& point) const {
  switch (elementModel(primitive.element).truth) {
    case TruthRule::kGround:
      return Label::kGround;
    case TruthRule::kObstacle:
      return Label::kObstacle;
    case TruthRule::kAuto:
      break;
  }
  return point.z() - terrain_->height(point.x(), point.y()) <= robot_height_ ? Label::kObstacle
                                                                             : Label::kAbove;
}

RayHit World::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const {
  RayHit hit;
  double best = t_max;
  double t = 0.0;
  if (terrain_->intersect(o, d, t_max, t)) {
    hit.kind = RayHit::Kind::kTerrain;
    hit.t = best = t;
    hit.label = Label::kGround;
  }
  if (primitives_.empty()) return hit;
  if (++ray_id_ == 0) {  // wrapped: clear the mailbox once every 2^32 rays
    std::fill(mailbox_.begin(), mailbox_.end(), 0);
    ray_id_ = 1;
  }
  // Walk the xy cells of the segment [0, best] (Amanatides-Woo in 2D).
  const double gx = (o.x() - x0_) / cell_, gy = (o.y() - y0_) / cell_;
  int i = static_cast<int>(std::floor(gx)), j = static_cast<int>(std::floor(gy));
  const int step_i = d.x() > 0 ? 1 : -1, step_j = d.y() > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double dt_i = d.x() != 0.0 ? cell_ / std::abs(d.x()) : inf;
  const double dt_j = d.y() != 0.0 ? cell_ / std::abs(d.y()) : inf;
  double next_i =
      d.x() != 0.0 ? ((d.x() > 0 ? std::floor(gx) + 1 - gx : gx - std::floor(gx)) * dt_i) : inf;
  double next_j =
      d.y() != 0.0 ? ((d.y() > 0 ? std::floor(gy) + 1 - gy : gy - std::floor(gy)) * dt_j) : inf;
  double t_cell = 0.0;
  int hit_index = -1;
  while (t_cell <= best) {
    if (i >= 0 && j >= 0 && i < nx_ && j < ny_) {
      const std::size_t c = static_cast<std::size_t>(j) * nx_ + i;
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const std::uint32_t id = cell_items_[k];
        if (mailbox_[id] == ray_id_) continue;
        mailbox_[id] = ray_id_;
        if (primitives_[id].intersect(o, d, best, t)) {
          best = t;
          hit_index = static_cast<int>(id);
        }
      }
    } else if ((i < 0 && step_i < 0) || (i >= nx_ && step_i > 0) || (j < 0 && step_j < 0) ||
               (j >= ny_ && step_j > 0)) {
      break;  // leaving the grid for good
    }
    const double exit = std::min(next_i, next_j);
    if (exit >= best) break;  // the best hit lies within this cell
    t_cell = exit;
    if (next_i < next_j) {
      i += step_i;
      next_i += dt_i;
    } else {
      j += step_j;
      next_j += dt_j;
    }
  }
  if (hit_index >= 0) {
    hit.kind = RayHit::Kind::kPrimitive;
    hit.t = best;
    hit.primitive = hit_index;
    hit.label = truthOf(primitives_[hit_index], o + best * d);
  }
  return hit;
}

}  // namespace pcl_greenseg::sim
