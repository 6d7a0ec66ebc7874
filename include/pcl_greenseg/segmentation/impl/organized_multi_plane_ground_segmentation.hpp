#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include <pcl/console/print.h>

#include "pcl_greenseg/segmentation/organized_multi_plane_ground_segmentation.h"

namespace pcl_greenseg {

/// PCL's plane-equation comparator with its depth dependence off whatever OMPS asks for;
/// used without a camera pose, see the class comment.
template <typename PointT>
class OrganizedMultiPlaneGroundSegmentation<PointT>::ConstantThresholdComparator
    : public pcl::PlaneCoefficientComparator<PointT, pcl::Normal> {
 public:
  bool compare(int idx1, int idx2) const override {
    const auto& d = *this->plane_coeff_d_;
    return std::abs(d[idx1] - d[idx2]) < this->distance_threshold_ &&
           (*this->normals_)[idx1].getNormalVector3fMap().dot(
               (*this->normals_)[idx2].getNormalVector3fMap()) > this->angular_threshold_;
  }
};

template <typename PointT>
OrganizedMultiPlaneGroundSegmentation<PointT>::OrganizedMultiPlaneGroundSegmentation()
    : constant_comparator_(pcl::make_shared<ConstantThresholdComparator>()),
      depth_comparator_(pcl::make_shared<DepthThresholdComparator>()) {}

template <typename PointT>
OrganizedMultiPlaneGroundSegmentation<PointT>::OrganizedMultiPlaneGroundSegmentation(
    const OrganizedMultiPlaneGroundSegmentation& other)
    : pcl::PCLBase<PointT>(other),
      constant_comparator_(pcl::make_shared<ConstantThresholdComparator>()),
      depth_comparator_(pcl::make_shared<DepthThresholdComparator>()) {
  copySettings(other);
}

template <typename PointT>
OrganizedMultiPlaneGroundSegmentation<PointT>&
OrganizedMultiPlaneGroundSegmentation<PointT>::operator=(
    const OrganizedMultiPlaneGroundSegmentation& other) {
  if (this != &other) {
    input_ = other.input_;
    indices_ = other.indices_;
    this->fake_indices_ = other.fake_indices_;
    copySettings(other);
    // Work buffers are never shared; the estimator is remade for the next frame.
    normal_estimation_.reset();
    normal_estimation_width_ = normal_estimation_height_ = 0;
  }
  return *this;
}

template <typename PointT>
void OrganizedMultiPlaneGroundSegmentation<PointT>::copySettings(
    const OrganizedMultiPlaneGroundSegmentation& other) {
  parameters_ = other.parameters_;
  has_camera_pose_ = other.has_camera_pose_;
  camera_to_cloud_ = other.camera_to_cloud_;
  cloud_to_camera_ = other.cloud_to_camera_;
  min_inliers_ = other.min_inliers_;
  angular_threshold_ = other.angular_threshold_;
  distance_threshold_ = other.distance_threshold_;
  maximum_curvature_ = other.maximum_curvature_;
  normal_method_ = other.normal_method_;
  max_depth_change_factor_ = other.max_depth_change_factor_;
  normal_smoothing_size_ = other.normal_smoothing_size_;
  plane_ = other.plane_;
  plane_found_ = other.plane_found_;
  in_ground_ = other.in_ground_;
}

template <typename PointT>
void OrganizedMultiPlaneGroundSegmentation<PointT>::setCameraPose(
    const Eigen::Isometry3f& camera_to_cloud) {
  camera_to_cloud_ = camera_to_cloud;
  cloud_to_camera_ = camera_to_cloud.inverse();
  has_camera_pose_ = true;
}

template <typename PointT>
void OrganizedMultiPlaneGroundSegmentation<PointT>::clearOutputs(
    pcl::PointIndices& ground, pcl::ModelCoefficients& coefficients) {
  ground.indices.clear();
  coefficients.values.clear();
  plane_found_ = false;
  in_ground_.clear();
}

template <typename PointT>
void OrganizedMultiPlaneGroundSegmentation<PointT>::fillWorkCloud() {
  // Pixels outside the indices become holes, so neither stage can use them.
  PointT hidden;
  hidden.x = hidden.y = hidden.z = std::numeric_limits<float>::quiet_NaN();
  work_->header = input_->header;
  work_->points.assign(input_->size(), hidden);
  work_->width = input_->width;
  work_->height = input_->height;
  work_->is_dense = false;
  for (const auto i : *indices_) (*work_)[i] = (*input_)[i];
  if (!has_camera_pose_) return;
  // Inverse of Eq. 1 (NaN stays NaN).
  for (const auto i : *indices_) {
    auto xyz = (*work_)[i].getVector3fMap();
    xyz = cloud_to_camera_ * Eigen::Vector3f(xyz);
  }
}

template <typename PointT>
void OrganizedMultiPlaneGroundSegmentation<PointT>::regionPlanesToCloudFrame() {
  // n_c^T q + d_c = 0 with q = R^T (p - t): (R n_c)^T p + d_c - (R n_c)^T t = 0.
  const Eigen::Matrix3f rotation = camera_to_cloud_.linear();
  const Eigen::Vector3f translation = camera_to_cloud_.translation();
  for (auto& coefficients : region_coefficients_) {
    if (coefficients.values.size() != 4) continue;
    auto& v = coefficients.values;
    const Eigen::Vector3f n = rotation * Eigen::Vector3f(v[0], v[1], v[2]);
    const float d = v[3] - n.dot(translation);
    v = {n.x(), n.y(), n.z(), d};
  }
}

template <typename PointT>
int OrganizedMultiPlaneGroundSegmentation<PointT>::groundRegion(GroundPlane& plane) const {
  int best = -1;
  std::size_t best_size = 0;
  for (std::size_t k = 0; k < region_coefficients_.size(); ++k) {
    GroundPlane candidate;
    if (!GroundPlane::fromCoefficients(region_coefficients_[k], candidate)) continue;
    if (candidate.inclineDegrees() > parameters_.max_incline) continue;  // Eq. 4
    // Strictly larger: among equal regions the first in raster order wins.
    if (region_inliers_[k].indices.size() > best_size) {
      best_size = region_inliers_[k].indices.size();
      best = static_cast<int>(k);
      plane = candidate;
    }
  }
  return best;
}

template <typename PointT>
bool OrganizedMultiPlaneGroundSegmentation<PointT>::segment(pcl::PointIndices& ground,
                                                            pcl::ModelCoefficients& coefficients) {
  clearOutputs(ground, coefficients);
  if (!this->initCompute()) return false;
  if (!input_->isOrganized()) {
    PCL_ERROR(
        "[pcl_greenseg::OrganizedMultiPlaneGroundSegmentation::segment] The input cloud is not "
        "organized (height 1): OrganizedMultiPlaneSegmentation needs the image grid.\n");
    this->deinitCompute();
    return false;
  }
  if (input_->width < minimumImageSide() || input_->height < minimumImageSide()) {
    PCL_ERROR(
        "[pcl_greenseg::OrganizedMultiPlaneGroundSegmentation::segment] The image is %u x %u "
        "pixels, IntegralImageNormalEstimation needs at least %u x %u.\n",
        input_->width, input_->height, minimumImageSide(), minimumImageSide());
    this->deinitCompute();
    return false;
  }
  ground.header = coefficients.header = input_->header;
  fillWorkCloud();

  if (!normal_estimation_ || normal_estimation_width_ != work_->width ||
      normal_estimation_height_ != work_->height) {
    normal_estimation_.emplace();
    normal_estimation_width_ = work_->width;
    normal_estimation_height_ = work_->height;
  }
  NormalEstimation& estimation = *normal_estimation_;
  estimation.setNormalEstimationMethod(normal_method_);
  estimation.setMaxDepthChangeFactor(max_depth_change_factor_);
  estimation.setNormalSmoothingSize(normal_smoothing_size_);
  if (has_camera_pose_)
    estimation.setViewPoint(0.0F, 0.0F, 0.0F);  // the camera, PCL's default
  else
    estimation.setViewPoint(0.0F, 0.0F, 1000.0F);  // "up", see the class comment
  estimation.setInputCloud(work_);
  estimation.compute(*normals_);

  if (has_camera_pose_)
    segmentation_.setComparator(depth_comparator_);  // t * z^2, as OMPS sets it
  else
    segmentation_.setComparator(constant_comparator_);
  segmentation_.setInputCloud(work_);
  segmentation_.setInputNormals(normals_);
  segmentation_.setMinInliers(min_inliers_);
  segmentation_.setAngularThreshold(angular_threshold_);
  segmentation_.setDistanceThreshold(distance_threshold_);
  segmentation_.setMaximumCurvature(maximum_curvature_);
  segmentation_.setProjectPoints(false);
  region_coefficients_.clear();
  region_inliers_.clear();
  region_centroids_.clear();
  region_covariances_.clear();
  // PCL's connected components resize these without resetting them: stale labels of the
  // previous frame would read as already visited, stale indices would accumulate.
  component_labels_.clear();
  component_indices_.clear();
  segmentation_.segment(region_coefficients_, region_inliers_, region_centroids_,
                        region_covariances_, component_labels_, component_indices_);
  if (has_camera_pose_) regionPlanesToCloudFrame();

  GroundPlane plane;
  const int best = groundRegion(plane);
  if (best >= 0) {
    plane_ = plane;
    plane_found_ = true;
    ground.indices = region_inliers_[static_cast<std::size_t>(best)].indices;
    if (!std::is_sorted(ground.indices.begin(), ground.indices.end()))
      std::sort(ground.indices.begin(), ground.indices.end());
    coefficients = plane_.toCoefficients();
    coefficients.header = input_->header;
    in_ground_.assign(input_->size(), 0);
    for (const auto i : ground.indices) in_ground_[static_cast<std::size_t>(i)] = 1;
  }
  this->deinitCompute();
  return plane_found_;
}

template <typename PointT>
void OrganizedMultiPlaneGroundSegmentation<PointT>::applyLabels(PointCloud& cloud) const {
  if (indices_)
    applyGroundSetLabels(cloud, *indices_, in_ground_, plane_found_ ? &plane_ : nullptr,
                         parameters_);
}

}  // namespace pcl_greenseg
