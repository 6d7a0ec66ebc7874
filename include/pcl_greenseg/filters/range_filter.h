#pragma once

#include <cmath>

#include <pcl/filters/filter_indices.h>
#include <Eigen/Geometry>

#include "pcl_greenseg/common/parameters.h"

namespace pcl_greenseg {

/// The range pre-filters on a cloud already in base_link: finite points whose distance from
/// the camera lies in [min_distance_filtered, max_distance_filtered] (Table 2) and whose
/// xy distance from the robot is at least d_min (Eq. 2). The camera pose in base_link
/// (the extrinsics of Eq. 1) tells where the camera is and where it looks; camera depth is
/// the optical z, (p - t) . R e_z.
template <typename PointT>
class RangeFilter : public pcl::FilterIndices<PointT> {
 public:
  using Ptr = pcl::shared_ptr<RangeFilter<PointT>>;
  using ConstPtr = pcl::shared_ptr<const RangeFilter<PointT>>;

  explicit RangeFilter(bool extract_removed_indices = false)
      : pcl::FilterIndices<PointT>(extract_removed_indices) {
    this->filter_name_ = "RangeFilter";
  }

  /// Takes min/max_distance_filtered, radial_min_distance and distance_reference.
  void setParameters(const GreenSegParameters& parameters);

  void setCameraPose(const Eigen::Isometry3f& camera_to_base) { camera_to_base_ = camera_to_base; }
  const Eigen::Isometry3f& getCameraPose() const { return camera_to_base_; }
  void setDistanceLimits(float min_distance, float max_distance) {
    min_distance_ = min_distance;
    max_distance_ = max_distance;
  }
  void setRadialMinDistance(float d_min) { d_min_ = d_min; }
  void setDistanceReference(DistanceReference reference) { reference_ = reference; }

  /// The distance the Table 2 limits apply to, for one base_link point.
  float cameraDistance(const Eigen::Vector3f& p) const {
    return distanceFrom(p - camera_to_base_.translation(), camera_to_base_.linear().col(2),
                        reference_);
  }

 protected:
  void applyFilter(pcl::Indices& indices) override;

 private:
  /// Eq. 2 and the Table 2 limits for one base_link point, as the filter applies them.
  class Test {
   public:
    bool operator()(const Eigen::Vector3f& p) const {
      const float distance = distanceFrom(p - camera_, optical_axis_, reference_);
      // A point with a coordinate that is not finite has no finite distance: removed.
      return std::isfinite(distance) && distance >= min_distance_ && distance <= max_distance_ &&
             p.x() * p.x() + p.y() * p.y() >= d_min_squared_;
    }

   private:
    friend class RangeFilter;
    Eigen::Vector3f camera_, optical_axis_;
    float min_distance_ = 0.0F, max_distance_ = 0.0F, d_min_squared_ = 0.0F;
    DistanceReference reference_ = DistanceReference::kCameraDepth;
  };
  /// The test with this filter's settings now, in locals for applyFilter's loop.
  Test test() const {
    Test t;
    t.camera_ = camera_to_base_.translation();
    t.optical_axis_ = camera_to_base_.linear().col(2);
    t.min_distance_ = min_distance_;
    t.max_distance_ = max_distance_;
    t.d_min_squared_ = d_min_ * d_min_;
    t.reference_ = reference_;
    return t;
  }

  /// cameraDistance of the point `from_camera` away from the camera, which looks along
  /// `optical_axis`.
  static float distanceFrom(const Eigen::Vector3f& from_camera, const Eigen::Vector3f& optical_axis,
                            DistanceReference reference) {
    return reference == DistanceReference::kRange ? from_camera.norm()
                                                  : from_camera.dot(optical_axis);
  }

  Eigen::Isometry3f camera_to_base_ = Eigen::Isometry3f::Identity();
  float min_distance_ = 0.3F;
  float max_distance_ = 3.0F;
  float d_min_ = 0.3F;
  DistanceReference reference_ = DistanceReference::kCameraDepth;
};

}  // namespace pcl_greenseg
