#pragma once

#include <cstddef>

namespace pcl_greenseg {

/// The moments of Eq. 10's sphere over one run of an image row, eight samples at a time:
/// the real-time sphere of BoxLocalSurfaceEstimation reads its samples from structure-of-
/// arrays copies of the cloud, so that a row's samples are contiguous floats.
struct SphereRowMoments {
  static constexpr int kLanes = 8;
  static constexpr int kChannels = 10;  ///< n, x, y, z, xx, xy, xz, yy, yz, zz about the centre
  alignas(32) float lanes[kChannels][kLanes] = {};

  /// One run of samples: `count` floats from offset `at` of each coordinate array.
  struct Run {
    std::size_t at;
    int count;
  };

  /// Adds the samples k = 0 .. count - 1 of x, y, z that lie within sqrt(r2) of the centre
  /// (Eq. 10). Points that must not count hold a coordinate far away (kFar); NaN never counts.
  /// Reads up to kLanes - 1 floats past count: the arrays need that much padding.
  void add(const float* x, const float* y, const float* z, int count, float cx, float cy, float cz,
           float r2) {
    const Run run{0, count};
    addRuns(x, y, z, &run, 1, cx, cy, cz, r2);
  }
  /// add() for each run in turn, the lanes held in registers from one run to the next: the
  /// same sums bit for bit, without a call and the lanes' loads and stores per image row.
  void addRuns(const float* x, const float* y, const float* z, const Run* runs, int run_count,
               float cx, float cy, float cz, float r2);
  /// The lanes' totals, in double for the eigen decomposition.
  void total(double (&sums)[kChannels]) const;

  static constexpr float kFar = 1.0e9F;
};

}  // namespace pcl_greenseg
