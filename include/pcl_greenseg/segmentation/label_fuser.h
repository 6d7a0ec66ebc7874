#pragma once

#include <cstdint>
#include <vector>

#include <pcl/PointIndices.h>
#include <pcl/filters/filter.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/common/parameters.h"

namespace pcl_greenseg {

/// Fuses the verification stage into the base labels (Eqs. 20-21). Input: the cloud with
/// its base labels (Eq. 6). Output: the same cloud (same size and organization) where
///   - base ground inside the verified region stays ground (Eq. 20);
///   - base ground outside it ("rejected ground") becomes noise when it has no local surface
///     (NaN normal: |N_i| < n_neighbors, Sec. 3.2.1) or kappa_i > kappa_noise (isotropic
///     scatter), and obstacle otherwise — the paper leaves "obstacle or noise depending on
///     kappa" open; this is the rule, and kappa_noise = 1/3 gives the purely conservative one;
///   - every other label is kept.
/// The obstacle cloud of Eq. 21, P_obs^RG = P_obs U (P_ground^(0) \ P_ground^RG), is given
/// by getObstacleIndices(): base obstacles plus all rejected ground (also the part labelled
/// noise, as Eq. 21 reads, unless setObstaclesIncludeNoise(false)).
template <typename PointT>
class LabelFuser : public pcl::Filter<PointT> {
 public:
  using Ptr = pcl::shared_ptr<LabelFuser<PointT>>;
  using ConstPtr = pcl::shared_ptr<const LabelFuser<PointT>>;
  using NormalCloud = pcl::PointCloud<pcl::Normal>;

  LabelFuser() { this->filter_name_ = "LabelFuser"; }

  /// P_ground^RG, indices into the input.
  void setVerifiedGround(const pcl::PointIndices& region) { region_ = region.indices; }
  /// One normal per input point; points without a surface carry NaN.
  void setInputNormals(const NormalCloud::ConstPtr& normals) { normals_ = normals; }
  void setKappaNoise(float kappa_noise) { kappa_noise_ = kappa_noise; }
  void setObstaclesIncludeNoise(bool include) { obstacles_include_noise_ = include; }
  void setParameters(const GreenSegParameters& parameters) {
    kappa_noise_ = static_cast<float>(parameters.kappa_noise);
  }

  /// P_obs^RG after filter().
  const pcl::Indices& getObstacleIndices() const { return obstacles_; }

  /// filter() into the input cloud itself: pcl::Filter copies the whole cloud when output
  /// and input are one object; a per-frame pipeline has no use for that copy. `cloud` must
  /// be the input cloud.
  void fuseInPlace(pcl::PointCloud<PointT>& cloud);

 protected:
  void applyFilter(pcl::PointCloud<PointT>& output) override;

 private:
  void relabel(pcl::PointCloud<PointT>& output);

  pcl::Indices region_;
  std::vector<std::uint8_t> verified_;
  NormalCloud::ConstPtr normals_;
  float kappa_noise_ = 0.25F;
  bool obstacles_include_noise_ = true;
  pcl::Indices obstacles_;
};

}  // namespace pcl_greenseg
