#include "pcl_greenseg/features/centroid_grid.h"

#include <algorithm>

namespace pcl_greenseg {

void CentroidGrid::build(const pcl::PointCloud<pcl::PointXYZ>& points, double radius) {
  // PCL's KdTreeFLANN hands FLANN the squared radius as float.
  r2_ = static_cast<float>(radius * radius);
  // Cubes a thousandth wider than r: two points closer than r then never lie two cubes apart
  // however x / side rounds (float's error at 10 m and r = 1 cm is 6e-5 of a cube).
  side_ = static_cast<float>(radius * 1.001);
  keyed_.clear();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    keyed_.emplace_back(key(cube(p.x), cube(p.y), cube(p.z)), static_cast<std::uint32_t>(i));
  }
  std::sort(keyed_.begin(), keyed_.end());
  cubes_.clear();
  cube_begin_.clear();
  x_.resize(keyed_.size());
  y_.resize(keyed_.size());
  z_.resize(keyed_.size());
  index_.resize(keyed_.size());
  for (std::size_t k = 0; k < keyed_.size(); ++k) {
    if (cubes_.empty() || cubes_.back() != keyed_[k].first) {
      cubes_.push_back(keyed_[k].first);
      cube_begin_.push_back(static_cast<std::uint32_t>(k));
    }
    const auto& p = points[keyed_[k].second];
    x_[k] = p.x;
    y_[k] = p.y;
    z_[k] = p.z;
    index_[k] = keyed_[k].second;
  }
  cube_begin_.push_back(static_cast<std::uint32_t>(keyed_.size()));
}

}  // namespace pcl_greenseg
