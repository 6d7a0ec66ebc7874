#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace pcl_greenseg {

/// The voxel grids of the unorganized path (VoxelLocalSurfaceEstimation,
/// VoxelSeededRegionGrowing, CentroidGrid) share one key: 21 bits a coordinate, offset by
/// 2^20 cells (+-10 km at 1 cm); points farther out share the outermost cells, NaN the
/// lowest one.
constexpr std::uint64_t kVoxelOffset = 1U << 20;
constexpr std::uint64_t kVoxelMaxBin = (1U << 21) - 1;

/// The cell of coordinate x along one axis, for cells of edge `size`.
inline std::uint64_t voxelBin(float x, float size) {
  const float scaled = std::floor(x / size) + static_cast<float>(kVoxelOffset);
  return static_cast<std::uint64_t>(
      std::min(static_cast<float>(kVoxelMaxBin), std::max(0.0F, scaled)));
}

/// The key of cell (x, y, z): sorted keys run along z, then y, then x.
inline std::uint64_t voxelKey(std::uint64_t x, std::uint64_t y, std::uint64_t z) {
  return (x << 42) | (y << 21) | z;
}

}  // namespace pcl_greenseg
