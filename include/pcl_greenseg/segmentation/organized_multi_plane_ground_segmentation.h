#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/pcl_base.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/organized_multi_plane_segmentation.h>
#include <pcl/segmentation/plane_coefficient_comparator.h>
#include <Eigen/Geometry>
#include <Eigen/StdVector>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/segmentation/ground_plane.h"
#include "pcl_greenseg/segmentation/ground_set_labels.h"

namespace pcl_greenseg {

/// `organized_multiplane`: ground as PCL's organized plane extraction sees it.
/// pcl::IntegralImageNormalEstimation, then pcl::OrganizedMultiPlaneSegmentation (connected
/// components of pixels with similar plane equations, a PCA plane per component); the
/// largest plane within theta_max of the cloud's z (Eq. 4) is ground, its region's pixels
/// the ground set, and the rest is split by height on that plane (classifyAgainstGroundSet:
/// in-band pixels outside the region are obstacles). Input: an organized cloud (base_link),
/// indices = the valid points; pixels outside the indices are NaN in a work copy, so PCL
/// never sees them. Deterministic (no sampling). Work buffers are members: one object per
/// thread, frames of one size reuse them.
///
/// With a camera pose (setCameraPose), as a PCL user runs it: the work copy holds the
/// indexed points in the camera frame, where z is depth, and both PCL stages run there on
/// their own terms: normals face the camera (view point = its origin), OMPS's plane-distance
/// threshold is depth dependent, t * z^2, as OMPS always sets it (a depth camera's noise
/// grows with z^2). Each region's plane is then taken back to the cloud frame, where the
/// Eq. 4 rule picks the ground.
///
/// Without a pose the cloud's frame is all there is, and base_link breaks two of OMPS's
/// assumptions about z:
/// - Normals are flipped towards a view point 1 km above the base_link origin: every normal
///   not within a fraction of a degree of horizontal points up, so all ground candidates
///   agree in sign whatever the mount; vertical faces point towards the robot's z axis.
///   (PCL's default, the cloud's sensor origin, is 0 here, on the floor itself: floor
///   normals flip at random and on learn0 only 4 % of the table joins the region.)
/// - t * z^2 with z = height, ~0 on the floor, would join no floor pixels at all. The
///   comparator is then PCL's own with depth dependence off (PlaneCoefficientComparator's
///   default mode, which OMPS cannot select): a constant t. Scaling t by |p|^2 in base_link
///   instead was tried: on learn0 the largest table region falls from 131,104 to 70,517
///   points (the origin sits on the table, so |p|^2 is much smaller than the camera depth).
/// IntegralImageNormalEstimation's border detection likewise reads z: without a pose its
/// "depth change" is a height step between neighbouring pixels (the top edge of an object
/// over the floor behind it), not an occlusion between surfaces of similar height.
/// Pixels without a normal (within normal_smoothing_size of the image border, next to a
/// hole or a hidden pixel) belong to no region, so in-band ones are obstacles.
template <typename PointT>
class OrganizedMultiPlaneGroundSegmentation : public pcl::PCLBase<PointT> {
 public:
  using Ptr = pcl::shared_ptr<OrganizedMultiPlaneGroundSegmentation<PointT>>;
  using ConstPtr = pcl::shared_ptr<const OrganizedMultiPlaneGroundSegmentation<PointT>>;
  using PointCloud = pcl::PointCloud<PointT>;
  using NormalCloud = pcl::PointCloud<pcl::Normal>;
  using NormalEstimation = pcl::IntegralImageNormalEstimation<PointT, pcl::Normal>;
  using NormalEstimationMethod = typename NormalEstimation::NormalEstimationMethod;

  OrganizedMultiPlaneGroundSegmentation();
  /// Copies take the settings, the input and the last result; their work buffers (and the
  /// PCL objects holding pointers into them) are their own.
  OrganizedMultiPlaneGroundSegmentation(const OrganizedMultiPlaneGroundSegmentation& other);
  OrganizedMultiPlaneGroundSegmentation& operator=(
      const OrganizedMultiPlaneGroundSegmentation& other);

  /// Takes h_ground, theta_max, H_robot and height_reference.
  void setParameters(const GreenSegParameters& parameters) { parameters_ = parameters; }
  const GreenSegParameters& getParameters() const { return parameters_; }

  /// The camera's pose in the cloud's frame (the Eq. 1 extrinsics: p_cloud = T * p_camera):
  /// normals and OMPS then run in the camera frame, see the class comment.
  void setCameraPose(const Eigen::Isometry3f& camera_to_cloud);
  /// Back to running in the cloud's frame (a cloud without a known camera).
  void clearCameraPose() { has_camera_pose_ = false; }
  bool hasCameraPose() const { return has_camera_pose_; }

  /// `ground` = the region's pixels (ascending), `coefficients` = its PCA plane (n_x, n_y,
  /// n_z, d) with n_z >= 0. Returns false with PCL_ERROR (outputs cleared) when the cloud
  /// is not organized or smaller than minimumImageSide() in either direction, false
  /// without error when no plane qualifies.
  bool segment(pcl::PointIndices& ground, pcl::ModelCoefficients& coefficients);

  /// The smallest width and height PCL 1.13's IntegralImageNormalEstimation can take: it
  /// skips a border of normal-smoothing-size pixels with unsigned loops that wrap around
  /// (and write far outside the output) when the image is narrower than twice that.
  std::uint32_t minimumImageSide() const {
    return 2 * static_cast<std::uint32_t>(std::max(0.0F, normal_smoothing_size_)) + 1;
  }

  const GroundPlane& getPlane() const { return plane_; }
  bool planeFound() const { return plane_found_; }

  /// As SacPlaneGroundSegmentation::applyLabels, with the region as the ground set.
  void applyLabels(PointCloud& cloud) const;

  /// The normals of the last segment() (NaN where IntegralImage gave none), in the frame
  /// they were estimated in: the camera's with a pose, else the cloud's.
  const NormalCloud& getNormals() const { return *normals_; }

  // ---- OMPS knobs: PCL's OrganizedMultiPlaneSegmentation defaults -------------------
  /// Smallest region (pixels, exclusive) that becomes a plane. Default 1000: at 640x480
  /// about 0.3 % of the image, large enough to ignore object tops, small enough for a
  /// floor seen past clutter.
  void setMinInliers(unsigned min_inliers) { min_inliers_ = min_inliers; }
  unsigned getMinInliers() const { return min_inliers_; }
  /// Largest angle between neighbouring normals in one region [rad]. Default 3 degrees:
  /// Kinect-class normal noise over a 10-pixel window stays well below it on a floor.
  void setAngularThreshold(double radians) { angular_threshold_ = radians; }
  double getAngularThreshold() const { return angular_threshold_; }
  /// Largest difference of d = n^T p between neighbours [m]: times the squared camera depth
  /// with a pose, the same at every range without (see above). Default 0.02.
  void setDistanceThreshold(double metres) { distance_threshold_ = metres; }
  double getDistanceThreshold() const { return distance_threshold_; }
  /// Largest PCA curvature lambda_0 / (lambda_0 + lambda_1 + lambda_2) of a region. Default
  /// 0.001: a flat floor's region is orders of magnitude below, a bent one is not a plane.
  void setMaximumCurvature(double curvature) { maximum_curvature_ = curvature; }
  double getMaximumCurvature() const { return maximum_curvature_; }

  // ---- IntegralImageNormalEstimation knobs: PCL's defaults, which its tutorial uses -----
  /// Default AVERAGE_3D_GRADIENT: the cheapest of the smoothed estimators on organized data.
  void setNormalEstimationMethod(NormalEstimationMethod method) { normal_method_ = method; }
  NormalEstimationMethod getNormalEstimationMethod() const { return normal_method_; }
  /// Steps between neighbouring pixels larger than factor * (|z| + 1) * 2 break the
  /// smoothing window (z: depth with a pose, else height). Default 0.02 (4 cm at z = 0).
  void setMaxDepthChangeFactor(float factor) { max_depth_change_factor_ = factor; }
  float getMaxDepthChangeFactor() const { return max_depth_change_factor_; }
  /// Smoothing window [pixels]; pixels this close to the image border get no normal.
  /// Default 10.
  void setNormalSmoothingSize(float pixels) { normal_smoothing_size_ = pixels; }
  float getNormalSmoothingSize() const { return normal_smoothing_size_; }

 protected:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;

 private:
  class ConstantThresholdComparator;
  using DepthThresholdComparator = pcl::PlaneCoefficientComparator<PointT, pcl::Normal>;
  using Segmentation = pcl::OrganizedMultiPlaneSegmentation<PointT, pcl::Normal, pcl::Label>;

  void copySettings(const OrganizedMultiPlaneGroundSegmentation& other);
  void clearOutputs(pcl::PointIndices& ground, pcl::ModelCoefficients& coefficients);
  /// The indexed points into work_ (in the camera frame with a pose), the rest NaN.
  void fillWorkCloud();
  /// Region planes from the camera frame to the cloud's: n = R n_c, d = d_c - n^T t.
  void regionPlanesToCloudFrame();
  /// Index of the largest region within theta_max, or -1.
  int groundRegion(GroundPlane& plane) const;

  GreenSegParameters parameters_;
  unsigned min_inliers_ = 1000;
  double angular_threshold_ = 3.0 * M_PI / 180.0;
  double distance_threshold_ = 0.02;
  double maximum_curvature_ = 0.001;
  NormalEstimationMethod normal_method_ = NormalEstimation::AVERAGE_3D_GRADIENT;
  float max_depth_change_factor_ = 0.02F;
  float normal_smoothing_size_ = 10.0F;

  bool has_camera_pose_ = false;
  Eigen::Isometry3f camera_to_cloud_ = Eigen::Isometry3f::Identity();
  Eigen::Isometry3f cloud_to_camera_ = Eigen::Isometry3f::Identity();

  GroundPlane plane_;
  bool plane_found_ = false;

  // Work buffers, reused frame to frame.
  // Recreated whenever the frame size changes: PCL 1.13's IntegralImage2D::setInput resizes
  // its integral images only when a frame grows, and a smaller frame after a larger one is
  // then summed with the old row stride (out-of-bounds reads, wrong normals). In place, not
  // on the heap: libpcl_features' deleting destructor (built as C++14, Eigen's aligned
  // operator delete) would free what this C++17 code allocated with the global new.
  std::optional<NormalEstimation> normal_estimation_;
  std::uint32_t normal_estimation_width_ = 0, normal_estimation_height_ = 0;
  Segmentation segmentation_;
  pcl::shared_ptr<ConstantThresholdComparator> constant_comparator_;
  pcl::shared_ptr<DepthThresholdComparator> depth_comparator_;
  typename PointCloud::Ptr work_ = pcl::make_shared<PointCloud>();
  NormalCloud::Ptr normals_ = pcl::make_shared<NormalCloud>();
  std::vector<pcl::ModelCoefficients> region_coefficients_;
  std::vector<pcl::PointIndices> region_inliers_;
  std::vector<Eigen::Vector4f, Eigen::aligned_allocator<Eigen::Vector4f>> region_centroids_;
  std::vector<Eigen::Matrix3f, Eigen::aligned_allocator<Eigen::Matrix3f>> region_covariances_;
  pcl::PointCloud<pcl::Label> component_labels_;
  std::vector<pcl::PointIndices> component_indices_;
  std::vector<std::uint8_t> in_ground_;  ///< per input point: in the ground region
};

}  // namespace pcl_greenseg
