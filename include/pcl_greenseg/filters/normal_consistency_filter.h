#pragma once

#include <cmath>

#include <Eigen/Core>

#include "pcl_greenseg/filters/normal_predicate_filter.h"
#include "pcl_greenseg/filters/raised_rule.h"
#include "pcl_greenseg/segmentation/ground_plane.h"

namespace pcl_greenseg {

/// rho_i = |m_i^T n| of Eq. 13: agreement of a local normal with the ground plane's.
inline float normalConsistency(const pcl::Normal& m, const Eigen::Vector3f& n) {
  return std::abs(m.normal_x * n.x() + m.normal_y * n.y() + m.normal_z * n.z());
}

/// Eq. 14: keeps the indexed points with rho_i >= rho_min (and, with setRaisedRule, those
/// the RaisedRule lets pass).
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
  void setPlaneNormal(const Eigen::Vector3f& n) { plane_.normal = n.normalized(); }
  /// The plane: its normal for rho, its offset for the raised rule's delta.
  void setGroundPlane(const GroundPlane& plane) {
    plane_ = plane;
    setPlaneNormal(plane.normal);
  }
  const Eigen::Vector3f& getPlaneNormal() const { return plane_.normal; }
  void setRhoMin(float rho_min) { rho_min_ = rho_min; }
  float getRhoMin() const { return rho_min_; }
  /// RaisedRule().rho_min = 0: off (the paper).
  void setRaisedRule(const RaisedRule& rule) { raised_ = rule; }
  /// The test itself, for a point with a local surface (hasSurface): callers that decide
  /// Eqs. 14 and 16 in one pass (GreenSegPipeline) use it without a filter pass of its own.
  bool accepts(const PointT& point, const pcl::Normal& m) const {
    const float rho = normalConsistency(m, plane_.normal);
    if (!(rho >= rho_min_)) return false;
    return !raised_.on() ||
           raised_.passes(rho, plane_.signedDistance(point.getVector3fMap()), m.curvature);
  }

 protected:
  bool passes(const PointT& point, const pcl::Normal& m) const override {
    return accepts(point, m);
  }

 private:
  GroundPlane plane_;
  float rho_min_ = 0.9F;
  RaisedRule raised_;
};

}  // namespace pcl_greenseg
