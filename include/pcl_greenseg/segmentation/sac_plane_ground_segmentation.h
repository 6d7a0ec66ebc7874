#pragma once

#include <cstdint>
#include <vector>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/pcl_base.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/segmentation/ground_plane.h"
#include "pcl_greenseg/segmentation/ground_set_labels.h"

namespace pcl_greenseg {

/// `sac_plane`: ground as a PCL user first writes it. One pcl::SACSegmentation with
/// SACMODEL_PERPENDICULAR_PLANE about base_link z, eps angle theta_max (the horizontal prior
/// of Eq. 4), distance threshold h_ground (Eq. 6's band), RANSAC with ransac_iterations
/// hypotheses and PCL's coefficient optimisation (one least-squares refit of the inliers and
/// their reselection: a single round of Eq. 7). Its inliers are ground, the rest is split by
/// height on the plane (classifyAgainstGroundSet). Deterministic: PCL seeds its samplers
/// with 12345 unless random seeds are asked for, and this class never asks. When RANSAC
/// finds no plane within theta_max PCL itself reports it on stderr (PCL_ERROR, two lines:
/// "RANSAC found no model", "No solution found").
template <typename PointT>
class SacPlaneGroundSegmentation : public pcl::PCLBase<PointT> {
 public:
  using Ptr = pcl::shared_ptr<SacPlaneGroundSegmentation<PointT>>;
  using ConstPtr = pcl::shared_ptr<const SacPlaneGroundSegmentation<PointT>>;
  using PointCloud = pcl::PointCloud<PointT>;

  SacPlaneGroundSegmentation() = default;

  /// Takes h_ground, theta_max, H_robot, ransac_iterations and height_reference.
  void setParameters(const GreenSegParameters& parameters) { parameters_ = parameters; }
  const GreenSegParameters& getParameters() const { return parameters_; }

  /// Input: cloud in base_link, indices = the valid (range-filtered) points; non-finite
  /// indexed points are skipped. `ground` = the RANSAC inliers of the refined plane,
  /// `coefficients` = (n_x, n_y, n_z, d) with n_z >= 0. Returns false (empty outputs) when
  /// no plane within max_incline is found.
  bool segment(pcl::PointIndices& ground, pcl::ModelCoefficients& coefficients);

  const GroundPlane& getPlane() const { return plane_; }
  bool planeFound() const { return plane_found_; }

  /// Writes the labels of the indexed points into `cloud` (the input or a copy of it):
  /// ground = the inliers of the last segment(), every other point by
  /// classifyAgainstGroundSet; non-finite points label 0. Points outside the indices are
  /// left alone.
  void applyLabels(PointCloud& cloud) const;

 protected:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;

 private:
  GreenSegParameters parameters_;
  pcl::SACSegmentation<PointT> sac_;
  GroundPlane plane_;
  bool plane_found_ = false;
  pcl::IndicesPtr finite_ = pcl::make_shared<pcl::Indices>();  ///< kept between frames
  std::vector<std::uint8_t> in_ground_;  ///< per input point: in the last ground set
};

}  // namespace pcl_greenseg
