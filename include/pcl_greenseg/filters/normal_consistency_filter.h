#pragma once

#include <cmath>

#include <Eigen/Core>

#include "pcl_greenseg/filters/normal_predicate_filter.h"
#include "pcl_greenseg/segmentation/ground_plane.h"

namespace pcl_greenseg {

/// rho_i = |m_i^T n| of Eq. 13: agreement of a local normal with the ground plane's.
inline float normalConsistency(const pcl::Normal& m, const Eigen::Vector3f& n) {
  return std::abs(m.normal_x * n.x() + m.normal_y * n.y() + m.normal_z * n.z());
}

/// Eq. 14: keeps the indexed points with rho_i >= rho_min.
template <typename PointT>
class NormalConsistencyFilter : public NormalPredicateFilter<PointT> {
 public:
  using Ptr = pcl::shared_ptr<NormalConsistencyFilter<PointT>>;
  using ConstPtr = pcl::shared_ptr<const NormalConsistencyFilter<PointT>>;

  explicit NormalConsistencyFilter(bool extract_removed_indices = false)
      : NormalPredicateFilter<PointT>(extract_removed_indices) {
    this->filter_name_ = "NormalConsistencyFilter";
  }

  /// n-hat of the fitted plane (normalised here).
  void setPlaneNormal(const Eigen::Vector3f& n) { n_ = n.normalized(); }
  void setGroundPlane(const GroundPlane& plane) { setPlaneNormal(plane.normal); }
  const Eigen::Vector3f& getPlaneNormal() const { return n_; }
  void setRhoMin(float rho_min) { rho_min_ = rho_min; }
  float getRhoMin() const { return rho_min_; }

 protected:
  bool passes(const pcl::Normal& m) const override { return normalConsistency(m, n_) >= rho_min_; }

 private:
  Eigen::Vector3f n_ = Eigen::Vector3f::UnitZ();
  float rho_min_ = 0.9F;
};

}  // namespace pcl_greenseg
