#pragma once

#include "pcl_greenseg/filters/normal_predicate_filter.h"

namespace pcl_greenseg {

/// Eq. 16: keeps the indexed points whose curvature kappa_i (pcl::Normal::curvature,
/// Eq. 15) is at most kappa_max.
template <typename PointT>
class CurvatureFilter : public NormalPredicateFilter<PointT> {
 public:
  using Ptr = pcl::shared_ptr<CurvatureFilter<PointT>>;
  using ConstPtr = pcl::shared_ptr<const CurvatureFilter<PointT>>;

  explicit CurvatureFilter(bool extract_removed_indices = false)
      : NormalPredicateFilter<PointT>(extract_removed_indices) {
    this->filter_name_ = "CurvatureFilter";
  }

  void setKappaMax(float kappa_max) { kappa_max_ = kappa_max; }
  float getKappaMax() const { return kappa_max_; }
  /// The test itself, for a point with a local surface (see NormalConsistencyFilter::accepts).
  bool accepts(const pcl::Normal& m) const { return m.curvature <= kappa_max_; }

 protected:
  bool passes(const PointT&, const pcl::Normal& m) const override { return accepts(m); }

 private:
  float kappa_max_ = 0.05F;
};

}  // namespace pcl_greenseg
