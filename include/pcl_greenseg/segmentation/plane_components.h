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
/// profile): every component that holds min_component_points (or covers min_component_area)
/// and whose mean delta lies
/// within component_band above the reference, or up to max(component_band, component_depth)
/// below it (a floor lower there, never a raised top), the reference being the lowest mean delta
/// among the large components (at least a quarter of the largest's size). Things stand on the
/// ground, so a flat top lies above the floor however large it is and however near the robot (a
/// slab in front of the camera can even hold more points than the table, and the plane can be
/// fitted to it); a quarter of the largest keeps the small pieces of a furrow on tilled ground from
/// becoming the reference. Not delta = 0 itself: Eq. 7 fits the plane to every point within
/// h_ground, so object bottoms and low tops lift it by a centimetre or more above the floor.
/// The region growers key components by any integer below the count given to reset(); all
/// three (kd-tree, organized, voxel) use it.
class PlaneComponents {
 public:
  void setParameters(const GreenSegParameters& parameters) {
    band_ = static_cast<float>(parameters.component_band);
    min_points_ = static_cast<double>(parameters.min_component_points);
    min_area_ = parameters.min_component_area;
    depth_ = static_cast<float>(std::max(parameters.component_band, parameters.component_depth));
  }
  /// Off (band 0): the paper's single seeded component.
  bool enabled() const { return band_ > 0.0F; }
  /// Whether the grower can give each point's footprint: then min_component_area (when set)
  /// sizes the components, else min_component_points.
  void setAreasKnown(bool known) { by_area_ = known && min_area_ > 0.0; }
  /// True when add() wants the point's footprint [m^2] as its size.
  bool byArea() const { return by_area_; }

  void reset(std::size_t key_count) {
    count_.assign(key_count, 0);
    size_.assign(key_count, 0.0);
    sum_.assign(key_count, 0.0);
  }
  /// `size`: the point's footprint under byArea(), else 1.
  void add(std::size_t key, float delta, double size = 1.0) {
    ++count_[key];
    size_[key] += size;
    sum_[key] += delta;
  }
  /// After the last add(): the reference, the lowest mean delta among the components of the
  /// minimum size and a quarter of the largest's size (none: nothing is accepted).
  void finish() {
    double largest = 0.0;
    for (const auto size : size_) largest = std::max(largest, size);
    const double large = std::max(minimum(), largest / 4.0);
    reference_ = std::numeric_limits<double>::infinity();
    for (std::size_t key = 0; key < count_.size(); ++key)
      if (count_[key] > 0 && size_[key] >= large)
        reference_ = std::min(reference_, sum_[key] / count_[key]);
  }
  bool accepted(std::size_t key) const {
    if (count_[key] == 0 || !(size_[key] >= minimum())) return false;
    const double offset = sum_[key] - reference_ * count_[key];  // count x (mean - reference)
    return offset <= double(band_) * count_[key] && -offset <= double(depth_) * count_[key];
  }

 private:
  double minimum() const { return by_area_ ? min_area_ : min_points_; }

  float band_ = 0.0F;
  float depth_ = 0.0F;  ///< below the reference: max(component_band, component_depth)
  double min_points_ = 100.0;
  double min_area_ = 0.0;
  bool by_area_ = false;
  std::vector<std::uint32_t> count_;
  std::vector<double> size_;
  std::vector<double> sum_;
  double reference_ = 0.0;
};

}  // namespace pcl_greenseg
