#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace pcl_greenseg {

class ThreadTeam;

/// The points of an organized cloud in 4 x 4 pixel tiles and 16 x 16 super-tiles, each
/// with its bounding box and raw moments, to gather the moments of the sphere of Eq. 10
/// around a point without visiting most of its points: a tile wholly inside or wholly
/// outside the sphere costs O(1), only the tiles on the sphere's surface are tested pixel
/// by pixel, a 2 x 2 quad at a time where the quad itself straddles (with FLANN's arithmetic, so
/// the sphere is the kd-tree's).
///
/// Queries come in groups: the tiles of a window, then the 2 x 2 quads of the tiles left
/// open, are classified once against the box of a group of nearby points (wholly inside
/// every point's sphere, wholly outside every one's, or open), and each point of the group
/// then classifies only the open quads. Points of one image tile lie within millimetres of
/// each other on a surface, so the open quads are little more than one point's
/// straddling ones.
///
/// Moments are n, sum d, sum d d^T (d = q - p) in the order n, x, y, z, xx, xy, xz, yy, yz,
/// zz. Buffers persist: frames of one size allocate nothing.
class SphereTileGrid {
 public:
  static constexpr int kTile = 4;   ///< pixels per tile side
  static constexpr int kSuper = 4;  ///< tiles per super-tile side
  static constexpr int kChannels = 10;

  /// Starts a frame: every pixel invalid. `origin` (near the points: the camera) anchors
  /// the raw moments, which are kept in double.
  void reset(int width, int height, const Eigen::Vector3f& origin);
  /// Pixel i holds a point of P_valid.
  void setPoint(std::size_t i, const Eigen::Vector3f& q) {
    const std::size_t at = i / width_ * padded_width_ + i % width_;
    xs_[at] = q.x(), ys_[at] = q.y(), zs_[at] = q.z();
  }
  /// Builds the tiles from the points set since reset(), on up to `threads` threads (the
  /// same tiles whatever the number): those of `team` when given, else threads of its own.
  void build(std::size_t threads = 1, ThreadTeam* team = nullptr);

  class Scratch;

  /// Classifies the tiles of the pixel box [u0, u1] x [v0, v1] against the spheres of
  /// radius^2 r2 around every point of the box [lo, hi]. The box of pixels must hold each
  /// of those spheres' points (a union of conservative windows).
  void classifyGroup(Scratch& scratch, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                     float r2, int u0, int v0, int u1, int v1) const;
  /// Moments about `at` of the group's tiles wholly inside every sphere (added to `inner`)
  /// and of those not wholly outside every sphere (`outer`): a bracket of each sphere.
  void groupBracket(const Scratch& scratch, const Eigen::Vector3f& at, double* inner,
                    double* outer) const;
  /// For a box [lo, hi] inside the group's (a few of its points): moments about lo of the
  /// points wholly inside every sphere around the box by their tile or quad (added to
  /// `inner`), and of those and the quads not wholly outside every one (`outer`).
  void boxBracket(const Scratch& scratch, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                  float r2, double* inner, double* outer) const;
  /// For p in the group's box: moments about p of the points wholly inside p's sphere by
  /// their tile or quad (added to `inner`), and of those and the quads straddling its
  /// surface (`outer`).
  void pointBracket(Scratch& scratch, const Eigen::Vector3f& p, float r2, double* inner,
                    double* outer) const;
  /// After pointBracket(p): adds the points of the straddling quads inside the sphere,
  /// tested one by one; `inner` then holds p's sphere exactly.
  void addStraddlingPoints(const Scratch& scratch, const Eigen::Vector3f& p, float r2,
                           double* inner) const;

 private:
  /// Boxes in float, structure of arrays: four are classified at once.
  struct Boxes {
    std::vector<float> lo_x, lo_y, lo_z, hi_x, hi_y, hi_z;
    void assignEmpty(std::size_t n);  ///< lo = +inf, hi = -inf: outside every sphere
    void grow(std::size_t n);         ///< at least n boxes, the first ones kept
    void set(std::size_t k, const Boxes& from, std::size_t at);
    void setEmpty(std::size_t k);
  };
  struct Grid {
    Boxes boxes;
    std::vector<double> raw;   ///< kChannels per tile: n, sum q, sum q q^T about origin_
    int across = 0, down = 0;  ///< across padded to a multiple of 4
  };
  static void resetGrid(Grid& grid, int across, int down);
  /// The group's open quads against the spheres around [lo, hi]: moments about lo of the
  /// wholly inside ones with the group's (to `inner`) and of those and the straddling ones
  /// (to `outer`); the straddling quads' corners to `straddling` when given.
  void bracketOpen(const Scratch& scratch, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                   float r2, double* inner, double* outer,
                   std::vector<std::pair<int, int>>* straddling) const;
  /// Adds the box and moments of children [begin, end) into their parents', parent(k) the
  /// index.
  template <typename Parent>
  static void mergeInto(const Grid& children, Grid& parents, std::size_t begin, std::size_t end,
                        Parent parent);

  int width_ = 0, height_ = 0;
  Eigen::Vector3f origin_ = Eigen::Vector3f::Zero();
  int padded_width_ = 0;
  std::vector<float> xs_, ys_, zs_;  ///< planar, padded to whole tiles; invalid far (1e15)
  Grid quads_, tiles_, supers_;      ///< 2 x 2 pixels (four per tile, in a row), tiles, supers

 public:
  /// What the queries of one group leave for the next (its inside tiles and quads summed;
  /// its open quads' boxes, moments and pixel corners). The grid itself is only read by the
  /// queries: threads query one grid at once, each with its own Scratch. Buffers only grow.
  class Scratch {
    friend class SphereTileGrid;

   public:
    /// Grows every buffer to at least the size of `other`'s: scratches that share a
    /// stream's windows between threads then stop allocating together, whichever thread
    /// met the largest window.
    void reserveLike(const Scratch& other);

   private:
    double group_inside_[kChannels] = {};
    double group_open_[kChannels] = {};
    Boxes open_;
    std::vector<std::size_t> open_quad_;
    std::vector<std::pair<int, int>> open_corner_;
    std::size_t open_count_ = 0;
    std::vector<std::pair<int, int>> straddling_;  ///< pixel corners of p's straddling quads
  };
};

}  // namespace pcl_greenseg
