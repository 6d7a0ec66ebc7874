#include "pcl_greenseg/features/sphere_tile_grid.h"

#include "pcl_greenseg/common/thread_team.h"

#include <algorithm>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace pcl_greenseg {

namespace {

// Four lanes of GCC/Clang vector extensions: SSE2 on x86-64, NEON on ARM, no intrinsics.
typedef float Float4 __attribute__((vector_size(16)));
typedef int Int4 __attribute__((vector_size(16)));

constexpr float kFar = 1e15F;  // invalid pixels: the sphere test drops them, 0 * far is 0
constexpr int kChannels = SphereTileGrid::kChannels;

Float4 broadcast(float x) { return Float4{x, x, x, x}; }

/// Bit l set when lane l of a comparison is true (all ones).
unsigned laneBits(const Int4& lanes) {
#if defined(__SSE2__)
  // One instruction instead of four lane extracts: the classification's inner loop.
  __m128i bits;
  std::memcpy(&bits, &lanes, sizeof(bits));
  return static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(bits)));
#else
  return static_cast<unsigned>((lanes[0] & 1) | (lanes[1] & 2) | (lanes[2] & 4) | (lanes[3] & 8));
#endif
}

/// The lowest set bit's lane, cleared: a loop over set bits mispredicts once per loop.
int takeLowest(unsigned& bits) {
  const int lane = __builtin_ctz(bits);
  bits &= bits - 1;
  return lane;
}

/// A query box [lo, hi] (a point when lo = hi) in lanes, with the sphere's radius^2 and a
/// relative margin of 1e-4 on it: far more than the float rounding of the box distances
/// or of FLANN's d^2, so a box called inside has every point inside by FLANN's test for
/// every query point, and one called outside none.
struct Query {
  Float4 lx, ly, lz, hx, hy, hz, inside2, outside2;
  Query(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, float r2)
      : lx(broadcast(lo.x())),
        ly(broadcast(lo.y())),
        lz(broadcast(lo.z())),
        hx(broadcast(hi.x())),
        hy(broadcast(hi.y())),
        hz(broadcast(hi.z())),
        inside2(broadcast(r2 * (1.0F - 1e-4F))),
        outside2(broadcast(r2 * (1.0F + 1e-4F))) {}
};

Float4 load4(const std::vector<float>& values, std::size_t k) {
  Float4 lanes;
  std::memcpy(&lanes, values.data() + k, sizeof(lanes));
  return lanes;
}

/// Four boxes at once against the query: bit l of `inside` when every point of box l is
/// within r of every query point, of `outside` when none is within r of any. Empty boxes
/// (lo = +inf, hi = -inf) are outside.
template <typename Boxes>
inline __attribute__((always_inline)) void classify4(const Boxes& boxes, std::size_t k,
                                                     const Query& q, unsigned& inside,
                                                     unsigned& outside) {
  const Float4 zero = broadcast(0.0F);
  const auto gap = [&zero](Float4 lo, Float4 hi, Float4 qlo, Float4 qhi) {
    const Float4 a = lo - qhi, b = qlo - hi;
    const Float4 m = a > b ? a : b;
    return m > zero ? m : zero;
  };
  const auto reach = [](Float4 lo, Float4 hi, Float4 qlo, Float4 qhi) {
    const Float4 a = hi - qlo, b = qhi - lo;
    return a > b ? a : b;
  };
  const Float4 lx = load4(boxes.lo_x, k), ly = load4(boxes.lo_y, k), lz = load4(boxes.lo_z, k);
  const Float4 hx = load4(boxes.hi_x, k), hy = load4(boxes.hi_y, k), hz = load4(boxes.hi_z, k);
  const Float4 gx = gap(lx, hx, q.lx, q.hx), gy = gap(ly, hy, q.ly, q.hy),
               gz = gap(lz, hz, q.lz, q.hz);
  const Float4 fx = reach(lx, hx, q.lx, q.hx), fy = reach(ly, hy, q.ly, q.hy),
               fz = reach(lz, hz, q.lz, q.hz);
  const Float4 near2 = gx * gx + gy * gy + gz * gz, far2 = fx * fx + fy * fy + fz * fz;
  outside = laneBits(near2 > q.outside2);
  inside = laneBits(far2 < q.inside2);
}

void addRaw(const double* raw, double* to) {
  for (int c = 0; c < kChannels; ++c) to[c] += raw[c];
}

/// Raw moments about the origin to moments about e (origin coordinates): sum d = S1 - n e,
/// sum d d^T = S2 - e S1^T - S1 e^T + n e e^T. Added into `to`.
void addRawAbout(const double* raw, const Eigen::Vector3d& e, double* to) {
  const double n = raw[0], sx = raw[1], sy = raw[2], sz = raw[3];
  to[0] += n;
  to[1] += sx - n * e.x(), to[2] += sy - n * e.y(), to[3] += sz - n * e.z();
  to[4] += raw[4] - 2.0 * e.x() * sx + n * e.x() * e.x();
  to[5] += raw[5] - e.x() * sy - e.y() * sx + n * e.x() * e.y();
  to[6] += raw[6] - e.x() * sz - e.z() * sx + n * e.x() * e.z();
  to[7] += raw[7] - 2.0 * e.y() * sy + n * e.y() * e.y();
  to[8] += raw[8] - e.y() * sz - e.z() * sy + n * e.y() * e.z();
  to[9] += raw[9] - 2.0 * e.z() * sz + n * e.z() * e.z();
}

/// Moments about p in float lanes. A few hundred points per lane at most and d d^T below
/// r^2, so the lanes keep ~1e-6 relative, far below any margin of a label.
struct LaneMoments {
  Float4 acc[kChannels] = {};
};

}  // namespace

void SphereTileGrid::Boxes::assignEmpty(std::size_t n) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (auto* lo : {&lo_x, &lo_y, &lo_z}) lo->assign(n, kInf);
  for (auto* hi : {&hi_x, &hi_y, &hi_z}) hi->assign(n, -kInf);
}

void SphereTileGrid::Boxes::grow(std::size_t n) {
  if (lo_x.size() >= n) return;
  n = std::max(n, 2 * lo_x.size());
  for (auto* values : {&lo_x, &lo_y, &lo_z, &hi_x, &hi_y, &hi_z}) values->resize(n);
}

void SphereTileGrid::Boxes::set(std::size_t k, const Boxes& from, std::size_t at) {
  lo_x[k] = from.lo_x[at], lo_y[k] = from.lo_y[at], lo_z[k] = from.lo_z[at];
  hi_x[k] = from.hi_x[at], hi_y[k] = from.hi_y[at], hi_z[k] = from.hi_z[at];
}

void SphereTileGrid::Boxes::setEmpty(std::size_t k) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  lo_x[k] = lo_y[k] = lo_z[k] = kInf;
  hi_x[k] = hi_y[k] = hi_z[k] = -kInf;
}

void SphereTileGrid::resetGrid(Grid& grid, int across, int down) {
  grid.across = (across + 3) / 4 * 4;
  grid.down = down;
  const std::size_t n = static_cast<std::size_t>(grid.across) * down;
  grid.boxes.assignEmpty(n);
  grid.raw.assign(n * kChannels, 0.0);
}

void SphereTileGrid::reset(int width, int height, const Eigen::Vector3f& origin) {
  width_ = width;
  height_ = height;
  origin_ = origin;
  // Padded to whole tiles: every 2 x 2 quad of a tile can be read without a bounds check.
  padded_width_ = (width + kTile - 1) / kTile * kTile;
  const std::size_t n =
      static_cast<std::size_t>(padded_width_) * ((height + kTile - 1) / kTile * kTile);
  xs_.assign(n, kFar);
  ys_.assign(n, kFar);
  zs_.assign(n, kFar);
}

void SphereTileGrid::build(std::size_t threads, ThreadTeam* team) {
  const int tiles_across = (width_ + kTile - 1) / kTile;
  const int tiles_down = (height_ + kTile - 1) / kTile;
  resetGrid(tiles_, tiles_across, tiles_down);
  // Quads: the 2 x 2 pixel quarters of every tile, four per tile in a row (top-left,
  // top-right, bottom-left, bottom-right) so a tile's quads are classified at once.
  const std::size_t quads = tiles_.raw.size() / kChannels * 4;
  quads_.boxes.assignEmpty(quads);
  quads_.raw.assign(quads * kChannels, 0.0);
  resetGrid(supers_, (tiles_across + kSuper - 1) / kSuper, (tiles_down + kSuper - 1) / kSuper);
  // Threads take bands of super-tile rows: a parent's children are all in its band and are
  // added in the same order as on one thread, so the sums are the same bit for bit.
  const std::size_t bands = std::max<std::size_t>(1, std::min<std::size_t>(threads, supers_.down));
  const auto superRow = [this, bands](std::size_t t) {
    return static_cast<int>(static_cast<std::size_t>(supers_.down) * t / bands);
  };
  Boxes& quad = quads_.boxes;
  const Eigen::Vector3d origin = origin_.cast<double>();
  const int across = tiles_.across, supers_across = supers_.across;
  const auto band = [&](std::size_t t) {
    const int ty0 = superRow(t) * kSuper, ty1 = std::min(tiles_down, superRow(t + 1) * kSuper);
    for (int v = ty0 * kTile; v < std::min(height_, ty1 * kTile); ++v) {
      const std::size_t row = static_cast<std::size_t>(v / kTile) * tiles_.across;
      const int quad_row = (v % kTile) / 2 * 2;
      for (int u = 0; u < width_; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * padded_width_ + u;
        if (xs_[i] == kFar) continue;
        const std::size_t k = (row + u / kTile) * 4 + quad_row + (u % kTile) / 2;
        const float x = xs_[i], y = ys_[i], z = zs_[i];
        quad.lo_x[k] = std::min(quad.lo_x[k], x), quad.hi_x[k] = std::max(quad.hi_x[k], x);
        quad.lo_y[k] = std::min(quad.lo_y[k], y), quad.hi_y[k] = std::max(quad.hi_y[k], y);
        quad.lo_z[k] = std::min(quad.lo_z[k], z), quad.hi_z[k] = std::max(quad.hi_z[k], z);
        const Eigen::Vector3d q = Eigen::Vector3d(x, y, z) - origin;
        double* raw = quads_.raw.data() + k * kChannels;
        raw[0] += 1.0, raw[1] += q.x(), raw[2] += q.y(), raw[3] += q.z();
        raw[4] += q.x() * q.x(), raw[5] += q.x() * q.y(), raw[6] += q.x() * q.z();
        raw[7] += q.y() * q.y(), raw[8] += q.y() * q.z(), raw[9] += q.z() * q.z();
      }
    }
    const std::size_t k0 = static_cast<std::size_t>(ty0) * across;
    const std::size_t k1 = static_cast<std::size_t>(ty1) * across;
    mergeInto(quads_, tiles_, 4 * k0, 4 * k1, [](std::size_t k) { return k / 4; });
    mergeInto(tiles_, supers_, k0, k1, [across, supers_across](std::size_t k) {
      const std::size_t ty = k / across, tx = k % across;
      return ty / kSuper * supers_across + tx / kSuper;
    });
  };
  if (team)
    team->run(bands, band);
  else
    runThreads(bands, band);
}

template <typename Parent>
void SphereTileGrid::mergeInto(const Grid& children, Grid& parents, std::size_t begin,
                               std::size_t end, Parent parent) {
  const Boxes& from = children.boxes;
  Boxes& to = parents.boxes;
  for (std::size_t k = begin; k < end; ++k) {
    if (children.raw[k * kChannels] == 0.0) continue;
    const std::size_t j = parent(k);
    to.lo_x[j] = std::min(to.lo_x[j], from.lo_x[k]),
    to.hi_x[j] = std::max(to.hi_x[j], from.hi_x[k]);
    to.lo_y[j] = std::min(to.lo_y[j], from.lo_y[k]),
    to.hi_y[j] = std::max(to.hi_y[j], from.hi_y[k]);
    to.lo_z[j] = std::min(to.lo_z[j], from.lo_z[k]),
    to.hi_z[j] = std::max(to.hi_z[j], from.hi_z[k]);
    addRaw(children.raw.data() + k * kChannels, parents.raw.data() + j * kChannels);
  }
}

void SphereTileGrid::Scratch::reserveLike(const Scratch& other) {
  const std::size_t n = other.open_quad_.size();
  if (open_quad_.size() < n) {
    open_.grow(n);
    open_quad_.resize(n);
    open_corner_.resize(n);
  }
  straddling_.reserve(other.straddling_.capacity());
}

void SphereTileGrid::classifyGroup(Scratch& s, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                                   float r2, int u0, int v0, int u1, int v1) const {
  std::fill(s.group_inside_, s.group_inside_ + kChannels, 0.0);
  std::fill(s.group_open_, s.group_open_ + kChannels, 0.0);
  s.open_count_ = 0;
  const Query query(lo, hi, r2);
  // An open tile: its four quads against the group, the open ones kept for the points.
  const auto open = [this, &s, &query](std::size_t k, int tx, int ty) {
    const std::size_t q0 = k * 4;
    unsigned inside = 0, outside = 0;
    classify4(quads_.boxes, q0, query, inside, outside);
    unsigned undecided = ~(inside | outside) & 0xFu;
    while (inside)
      addRaw(quads_.raw.data() + (q0 + takeLowest(inside)) * kChannels, s.group_inside_);
    if (!undecided) return;
    // Room for this tile's quads and the padding to whole lanes; the buffers only grow, so
    // a stream of frames stops allocating once they fit its largest window.
    if (s.open_quad_.size() < s.open_count_ + 8) {
      const std::size_t n = std::max(s.open_count_ + 8, 2 * s.open_quad_.size());
      s.open_.grow(n);
      s.open_quad_.resize(n);
      s.open_corner_.resize(n);
    }
    while (undecided) {
      const int quad = takeLowest(undecided);
      const std::size_t j = q0 + quad;
      s.open_.set(s.open_count_, quads_.boxes, j);
      s.open_quad_[s.open_count_] = j;
      s.open_corner_[s.open_count_] = {tx * kTile + (quad & 1) * 2, ty * kTile + (quad >> 1) * 2};
      ++s.open_count_;
      addRaw(quads_.raw.data() + j * kChannels, s.group_open_);
    }
  };
  // Tiles beyond the window but inside a visited super-tile change nothing: every sphere
  // lies in the window, and the classification of any tile is right on its own.
  constexpr int kSpan = kTile * kSuper;
  const int sx_first = u0 / kSpan, sx_last = u1 / kSpan;
  for (int sy = v0 / kSpan; sy <= v1 / kSpan; ++sy) {
    const int ty1 = std::min(tiles_.down, (sy + 1) * kSuper) - 1;
    for (int group = sx_first / 4 * 4; group <= sx_last; group += 4) {
      const std::size_t super_k0 = static_cast<std::size_t>(sy) * supers_.across + group;
      unsigned inside = 0, outside = 0;
      classify4(supers_.boxes, super_k0, query, inside, outside);
      const unsigned in_window = (0xFu << std::max(0, sx_first - group)) &
                                 (0xFu >> std::max(0, group + 3 - sx_last)) & 0xFu;
      inside &= in_window;
      unsigned descend = ~(outside | inside) & in_window;
      while (inside)
        addRaw(supers_.raw.data() + (super_k0 + takeLowest(inside)) * kChannels, s.group_inside_);
      while (descend) {
        const int sx = group + takeLowest(descend);
        for (int ty = sy * kSuper; ty <= ty1; ++ty) {
          const std::size_t k0 = static_cast<std::size_t>(ty) * tiles_.across + sx * kSuper;
          unsigned tiles_in = 0, tiles_out = 0;
          classify4(tiles_.boxes, k0, query, tiles_in, tiles_out);
          unsigned tiles_open = ~(tiles_out | tiles_in) & 0xFu;
          while (tiles_in)
            addRaw(tiles_.raw.data() + (k0 + takeLowest(tiles_in)) * kChannels, s.group_inside_);
          while (tiles_open) {
            const int t = takeLowest(tiles_open);
            open(k0 + t, sx * kSuper + t, ty);
          }
        }
      }
    }
  }
  // Pad to whole lanes with empty boxes, outside every sphere (the room is there: each tile
  // left at least four free entries).
  for (std::size_t k = s.open_count_; k % 4 != 0; ++k) s.open_.setEmpty(k);
}

void SphereTileGrid::groupBracket(const Scratch& s, const Eigen::Vector3f& at, double* inner,
                                  double* outer) const {
  const Eigen::Vector3d e = (at - origin_).cast<double>();
  double all[kChannels] = {};
  for (int c = 0; c < kChannels; ++c) all[c] = s.group_inside_[c] + s.group_open_[c];
  addRawAbout(s.group_inside_, e, inner);
  addRawAbout(all, e, outer);
}

void SphereTileGrid::bracketOpen(const Scratch& s, const Eigen::Vector3f& lo,
                                 const Eigen::Vector3f& hi, float r2, double* inner, double* outer,
                                 std::vector<std::pair<int, int>>* straddling_corners) const {
  double whole[kChannels] = {}, straddle[kChannels] = {};
  std::copy(s.group_inside_, s.group_inside_ + kChannels, whole);
  const Query query(lo, hi, r2);
  for (std::size_t k = 0; k < s.open_count_; k += 4) {
    unsigned inside = 0, outside = 0;
    classify4(s.open_, k, query, inside, outside);
    unsigned straddling = ~(inside | outside) & 0xFu;  // padded lanes are outside
    while (inside)
      addRaw(quads_.raw.data() + s.open_quad_[k + takeLowest(inside)] * kChannels, whole);
    while (straddling) {
      const std::size_t j = k + takeLowest(straddling);
      addRaw(quads_.raw.data() + s.open_quad_[j] * kChannels, straddle);
      if (straddling_corners) straddling_corners->push_back(s.open_corner_[j]);
    }
  }
  const Eigen::Vector3d e = (lo - origin_).cast<double>();
  addRawAbout(whole, e, inner);
  addRaw(whole, straddle);
  addRawAbout(straddle, e, outer);
}

void SphereTileGrid::boxBracket(const Scratch& s, const Eigen::Vector3f& lo,
                                const Eigen::Vector3f& hi, float r2, double* inner,
                                double* outer) const {
  bracketOpen(s, lo, hi, r2, inner, outer, nullptr);
}

void SphereTileGrid::pointBracket(Scratch& s, const Eigen::Vector3f& p, float r2, double* inner,
                                  double* outer) const {
  s.straddling_.clear();
  bracketOpen(s, p, p, r2, inner, outer, &s.straddling_);
}

void SphereTileGrid::addStraddlingPoints(const Scratch& s, const Eigen::Vector3f& p, float r2,
                                         double* inner) const {
  LaneMoments moments;
  const Float4 px = broadcast(p.x()), py = broadcast(p.y()), pz = broadcast(p.z()),
               radius2 = broadcast(r2);
  const Int4 one_bits = {0x3f800000, 0x3f800000, 0x3f800000, 0x3f800000};  // 1.0F
  Float4* acc = moments.acc;
  for (const auto& corner : s.straddling_) {
    // The quad's four pixels in four lanes; the planar arrays are padded to whole tiles.
    const std::size_t a = static_cast<std::size_t>(corner.second) * padded_width_ + corner.first;
    const std::size_t b = a + padded_width_;
    const Float4 qx = {xs_[a], xs_[a + 1], xs_[b], xs_[b + 1]};
    const Float4 qy = {ys_[a], ys_[a + 1], ys_[b], ys_[b + 1]};
    const Float4 qz = {zs_[a], zs_[a + 1], zs_[b], zs_[b + 1]};
    // The sphere test as FLANN draws it: d^2 < r^2, summed left to right in float.
    const Float4 dx = qx - px, dy = qy - py, dz = qz - pz;
    Float4 d2 = dx * dx;
    d2 = d2 + dy * dy;
    d2 = d2 + dz * dz;
    const Int4 w_bits = (d2 < radius2) & one_bits;
    Float4 w;
    std::memcpy(&w, &w_bits, sizeof(w));
    const Float4 wx = w * dx, wy = w * dy, wz = w * dz;
    acc[0] += w, acc[1] += wx, acc[2] += wy, acc[3] += wz;
    acc[4] += wx * dx, acc[5] += wx * dy, acc[6] += wx * dz;
    acc[7] += wy * dy, acc[8] += wy * dz, acc[9] += wz * dz;
  }
  for (int c = 0; c < kChannels; ++c)
    inner[c] += static_cast<double>(acc[c][0]) + acc[c][1] + acc[c][2] + acc[c][3];
}

}  // namespace pcl_greenseg
