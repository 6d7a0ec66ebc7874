#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "pcl_greenseg/common/parameters.h"

namespace pcl_greenseg {

/// Which components of the Eq. 18 graph are ground under component_band > 0 (the field
/// profile): every component that holds min_component_points and whose mean delta lies
/// within component_band of the reference: the lowest mean delta among the large
/// components (at least a quarter of the largest's points). Things stand on the ground, so a
/// flat top lies above the floor however large it is and however near the robot (a slab in
/// front of the camera can even hold more points than the table, and the plane can be fitted
/// to it); a quarter of the largest keeps the small pieces of a furrow on tilled ground from
/// becoming the reference. Not delta = 0 itself: Eq. 7 fits the plane to every point within
/// h_ground, so object bottoms and low tops lift it by a centimetre or more above the floor.
/// The region growers key components by any integer below the count given to reset(); all
/// three (kd-tree, organized, voxel) use it.
class PlaneComponents {
 public:
  void setParameters(const GreenSegParameters& parameters) {
    band_ = static_cast<float>(parameters.component_band);
    min_points_ = static_cast<std::uint32_t>(parameters.min_component_points);
  }
  /// Off (band 0): the paper's single seeded component.
  bool enabled() const { return band_ > 0.0F; }

  void reset(std::size_t key_count) {
    count_.assign(key_count, 0);
    sum_.assign(key_count, 0.0);
  }
  void add(std::size_t key, float delta) {
    ++count_[key];
    sum_[key] += delta;
  }
  /// After the last add(): the reference, the lowest mean delta among the components with
  /// min_component_points and a quarter of the largest's points (none: nothing is accepted).
  void finish() {
    std::uint32_t largest = 0;
    for (const auto count : count_) largest = std::max(largest, count);
    const std::uint32_t large = std::max(min_points_, (largest + 3) / 4);
    reference_ = std::numeric_limits<double>::infinity();
    for (std::size_t key = 0; key < count_.size(); ++key)
      if (count_[key] >= large) reference_ = std::min(reference_, sum_[key] / count_[key]);
  }
  bool accepted(std::size_t key) const {
    return count_[key] >= min_points_ &&
           std::abs(sum_[key] - reference_ * count_[key]) <= double(band_) * count_[key];
  }

 private:
  float band_ = 0.0F;
  std::uint32_t min_points_ = 100;
  std::vector<std::uint32_t> count_;
  std::vector<double> sum_;
  double reference_ = 0.0;
};

}  // namespace pcl_greenseg
