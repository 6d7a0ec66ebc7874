#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Core>

#include "pcl_greenseg/features/voxel_key.h"

namespace pcl_greenseg {

/// Every point within a fixed radius of a query, among a set of points such as the voxel
/// centroids of the unorganized fast path: a uniform grid of cubes of the radius's side, so
/// that a query reads the 27 cubes around it, nine runs of three cubes each in the order the
/// cubes are stored. It stands where a kd-tree (pcl::KdTreeFLANN) answered one radius
/// search per voxel: PCL's wrapper allocates its result vectors at every search (140k
/// allocations a 320x240 frame), and on points that lie on surfaces the 27 cubes hold about
/// three times the points the sphere does, read from contiguous memory.
///
/// The answer is the kd-tree's: the points j with squared distance |p_j - q|^2 < r^2,
/// computed in float x, y, z in that order, as FLANN's L2 distance does. Buffers persist
/// between builds: sets of similar size allocate nothing.
class CentroidGrid {
 public:
  /// Indexes `points` (the index of a point is its position; a point with a NaN coordinate
  /// is never within reach) for queries of radius `radius` (> 0).
  void build(const pcl::PointCloud<pcl::PointXYZ>& points, double radius);

  /// Calls visit(j, squared distance) for every indexed point j within the radius of `q`,
  /// cube by cube in storage order, points of a cube in ascending index: a fixed order, so
  /// that sums over the answer are the same from run to run.
  template <typename Visit>
  void forEachWithin(const Eigen::Vector3f& q, Visit visit) const;

  std::size_t size() const { return index_.size(); }

 private:
  /// The cube of x along one axis (voxel_key.h; points beyond +-10 km share the outermost
  /// cubes, their distances still computed exactly).
  std::int64_t cube(float x) const { return static_cast<std::int64_t>(voxelBin(x, side_)); }
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    return voxelKey(static_cast<std::uint64_t>(x), static_cast<std::uint64_t>(y),
                    static_cast<std::uint64_t>(z));
  }
  static constexpr auto kMaxCube = static_cast<std::int64_t>(kVoxelMaxBin);

  float r2_ = 0.0F, side_ = 1.0F;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed_;  ///< (cube key, point)
  std::vector<std::uint64_t> cubes_;                            ///< occupied keys, ascending
  std::vector<std::uint32_t> cube_begin_;  ///< per cube: where its points start; one more
  std::vector<float> x_, y_, z_;           ///< the points, cube by cube
  std::vector<std::uint32_t> index_;       ///< their indices
};

}  // namespace pcl_greenseg

#include "pcl_greenseg/features/impl/centroid_grid.hpp"
