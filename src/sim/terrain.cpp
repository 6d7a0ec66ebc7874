#include "pcl_greenseg/sim/terrain.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pcl_greenseg/sim/random.h"

namespace pcl_greenseg::sim {

namespace {

/// Value noise in [-1, 1]: hashed lattice values, smoothstep-blended, two octaves.
double valueNoise(std::uint64_t seed, double x, double y) {
  double sum = 0.0, weight = 0.0, amplitude = 1.0, frequency = 1.0;
  for (int octave = 0; octave < 2; ++octave) {
    const double fx = x * frequency, fy = y * frequency;
    const double ix = std::floor(fx), iy = std::floor(fy);
    const double ax = fx - ix, ay = fy - iy;
    const double sx = ax * ax * (3 - 2 * ax), sy = ay * ay * (3 - 2 * ay);
    const auto i = static_cast<std::int64_t>(ix), j = static_cast<std::int64_t>(iy);
    const std::uint64_t s = seed + static_cast<std::uint64_t>(octave);
    const double v00 = Random::hash01(s, i, j), v10 = Random::hash01(s, i + 1, j);
    const double v01 = Random::hash01(s, i, j + 1), v11 = Random::hash01(s, i + 1, j + 1);
    const double v = (v00 * (1 - sx) + v10 * sx) * (1 - sy) + (v01 * (1 - sx) + v11 * sx) * sy;
    sum += amplitude * (2 * v - 1);
    weight += amplitude;
    amplitude *= 0.5;
    frequency *= 2.0;
  }
  return sum / weight;
}

}  // namespace

Terrain::Terrain(const SceneDescription& scene, Zones zones, double x0, double x1, double y0,
                 double y1)
    : slope_x_(scene.slope_x),
      slope_y_(scene.slope_y),
      zones_(std::move(zones)),
      materials_(scene.materials),
      x0_(x0),
      y0_(y0),
      cell_(scene.terrain_cell),
      inv_cell_(1.0 / scene.terrain_cell) {
  for (const MaterialModel& m : materials_) {
    relief_lo_ = std::min(relief_lo_, m.offset - m.roughness);
    relief_hi_ = std::max(relief_hi_, m.offset + m.roughness);
    if (m.offset != 0.0 || m.roughness != 0.0) flat_ = false;
  }
  if (flat_) return;
  nx_ = static_cast<int>(std::ceil((x1 - x0) / cell_)) + 1;
  ny_ = static_cast<int>(std::ceil((y1 - y0) / cell_)) + 1;
  grid_.resize(static_cast<std::size_t>(nx_) * ny_);
  const std::uint64_t seed = Random::mix(scene.layout_seed ^ 0x7e77a1aULL);
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      const double x = x0_ + i * cell_, y = y0_ + j * cell_;
      const Material material = zones_(x, y);
      const MaterialModel& m = materials_[static_cast<int>(material)];
      const double noise = m.roughness > 0.0
                               ? m.roughness * valueNoise(seed + 17 * static_cast<int>(material),
                                                          x / m.wavelength, y / m.wavelength)
                               : 0.0;
      grid_[static_cast<std::size_t>(j) * nx_ + i] = static_cast<float>(m.offset + noise);
    }
  }
  // Relief bounds per block of kBlock x kBlock cells (its corner samples included): a ray
  // above a block's maximum skips the block in one step.
  bx_ = (nx_ - 1 + kBlock - 1) / kBlock;
  by_ = (ny_ - 1 + kBlock - 1) / kBlock;
  block_lo_.assign(static_cast<std::size_t>(bx_) * by_, std::numeric_limits<float>::max());
  block_hi_.assign(block_lo_.size(), std::numeric_limits<float>::lowest());
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      const float r = grid_[static_cast<std::size_t>(j) * nx_ + i];
      for (int bj = std::max(0, (j - 1) / kBlock); bj <= std::min(by_ - 1, j / kBlock); ++bj)
        for (int bi = std::max(0, (i - 1) / kBlock); bi <= std::min(bx_ - 1, i / kBlock); ++bi) {
          const std::size_t b = static_cast<std::size_t>(bj) * bx_ + bi;
          block_lo_[b] = std::min(block_lo_[b], r);
          block_hi_[b] = std::max(block_hi_[b], r);
        }
    }
}

Eigen::Vector3d Terrain::baseNormal() const {
  return Eigen::Vector3d(-slope_x_, -slope_y_, 1.0).normalized();
}

double Terrain::relief(double x, double y) const {
  if (flat_) return 0.0;
  const double gx = (x - x0_) * inv_cell_, gy = (y - y0_) * inv_cell_;
  if (!(gx >= 0 && gy >= 0 && gx < nx_ - 1 && gy < ny_ - 1))
    return materials_[static_cast<int>(zones_(x, y))].offset;
  const int i = static_cast<int>(gx), j = static_cast<int>(gy);
  const double ax = gx - i, ay = gy - j;
  const float* row = &grid_[static_cast<std::size_t>(j) * nx_ + i];
  return (row[0] * (1 - ax) + row[1] * ax) * (1 - ay) +
         (row[nx_] * (1 - ax) + row[nx_ + 1] * ax) * ay;
}

double Terrain::height(double x, double y) const { return baseHeight(x, y) + relief(x, y); }

bool Terrain::intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
                        double& t) const {
  // s(t): height of the ray above the base plane, linear in t.
  const double s0 = o.z() - baseHeight(o.x(), o.y());
  const double ds = d.z() - slope_x_ * d.x() - slope_y_ * d.y();
  if (flat_) {
    if (ds >= 0.0 || s0 <= 0.0) return false;
    t = -s0 / ds;
    return t <= t_max;
  }
  auto f = [&](double tt) { return s0 + tt * ds - relief(o.x() + tt * d.x(), o.y() + tt * d.y()); };
  if (ds >= 0.0 && s0 > relief_hi_) return false;  // above the relief and climbing
  double t_begin = 0.0, t_end = t_max;
  if (ds < 0.0) {
    if (s0 > relief_hi_) t_begin = (relief_hi_ - s0) / ds;
    t_end = std::min(t_max, (relief_lo_ - s0) / ds);
  }
  if (t_begin > t_end) return false;
  const double horizontal = std::sqrt(d.x() * d.x() + d.y() * d.y());
  // Two cells per step: a bump narrower than that may be passed through, and the ray then
  // ends on the surface behind it; either way the hit lies exactly on the surface.
  const double step = std::max(2.0 * cell_ / std::max(horizontal, 1e-9), 1e-4);
  double ta = t_begin, fa = f(ta);
  if (fa <= 0.0) {
    if (t_begin == 0.0) return false;  // the origin is under the floor
    t = ta;
    return true;
  }
  const double block = kBlock * cell_;
  while (ta < t_end) {
    // The block under the ray at ta, and where the ray leaves it.
    const double x = o.x() + ta * d.x(), y = o.y() + ta * d.y();
    const double gx = (x - x0_) / block, gy = (y - y0_) / block;
    const int bi = static_cast<int>(std::floor(gx)), bj = static_cast<int>(std::floor(gy));
    double t_block = t_end;
    if (d.x() != 0.0)
      t_block = std::min(
          t_block, ta + ((d.x() > 0 ? bi + 1 - gx : gx - bi) * block + 1e-9) / std::abs(d.x()));
    if (d.y() != 0.0)
      t_block = std::min(
          t_block, ta + ((d.y() > 0 ? bj + 1 - gy : gy - bj) * block + 1e-9) / std::abs(d.y()));
    double hi = relief_hi_;
    if (bi >= 0 && bj >= 0 && bi < bx_ && bj < by_)
      hi = block_hi_[static_cast<std::size_t>(bj) * bx_ + bi];
    if (std::min(s0 + ta * ds, s0 + t_block * ds) > hi + 1e-6) {  // above the whole block
      ta = t_block;
      fa = f(ta);
      continue;
    }
    if (ds < 0.0 && s0 + ta * ds > hi + 1e-6) {  // descend to the block's top first
      ta = (hi + 1e-6 - s0) / ds;
      fa = f(ta);
    }
    while (ta < t_block) {
      double tb = std::min(ta + step, t_block);
      double fb = f(tb);
      if (fb <= 0.0) {
        int side = 0;  // Illinois: halve the end that stays, or regula falsi crawls
        for (int k = 0; k < 12; ++k) {
          const double tm = ta + (tb - ta) * fa / (fa - fb);
          const double fm = f(tm);
          if (std::abs(fm) < 1e-5) {  // 10 um: far below the sensor's noise
            tb = tm;
            break;
          }
          if (fm > 0.0) {
            ta = tm;
            fa = fm;
            if (side == 1) fb *= 0.5;
            side = 1;
          } else {
            tb = tm;
            fb = fm;
            if (side == -1) fa *= 0.5;
            side = -1;
          }
        }
        t = tb;
        return true;
      }
      ta = tb;
      fa = fb;
    }
  }
  return false;
}

}  // namespace pcl_greenseg::sim
