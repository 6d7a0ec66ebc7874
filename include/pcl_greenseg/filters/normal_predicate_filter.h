#pragma once

#include <cmath>

#include <pcl/filters/filter_indices.h>
#include <pcl/point_types.h>

namespace pcl_greenseg {

/// Common base of the verification filters: keeps the indexed points whose local surface
/// (a pcl::Normal aligned with the input cloud: normals[i] belongs to input[i]) passes a
/// test. Points without a local surface (NaN normal) never pass and are not returned in
/// negative mode either, as pcl::PassThrough treats NaN coordinates. setNegative,
/// setKeepOrganized and the removed indices behave as in pcl::FilterIndices.
template <typename PointT>
class NormalPredicateFilter : public pcl::FilterIndices<PointT> {
 public:
  using NormalCloud = pcl::PointCloud<pcl::Normal>;

  explicit NormalPredicateFilter(bool extract_removed_indices)
      : pcl::FilterIndices<PointT>(extract_removed_indices) {}

  void setInputNormals(const NormalCloud::ConstPtr& normals) { normals_ = normals; }
  NormalCloud::ConstPtr getInputNormals() const { return normals_; }
  /// Whether a normal describes a local surface (the points without one never pass).
  static bool hasSurface(const pcl::Normal& normal) {
    return std::isfinite(normal.normal_x) && std::isfinite(normal.normal_y) &&
           std::isfinite(normal.normal_z) && std::isfinite(normal.curvature);
  }

 protected:
  /// The test of one point; only called for finite normals.
  virtual bool passes(const PointT& point, const pcl::Normal& normal) const = 0;

  void applyFilter(pcl::Indices& indices) override;

 private:
  NormalCloud::ConstPtr normals_;
};

}  // namespace pcl_greenseg
