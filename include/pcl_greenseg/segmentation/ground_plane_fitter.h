#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/pcl_base.h>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/segmentation/ground_plane.h"

namespace pcl_greenseg {

/// Eq. 6 for one point: ground within h_ground of a valid plane; otherwise obstacle,
/// above or noise by height, where the height is delta (HeightReference::kPlane, with a
/// plane) or the base_link z. Inline: applyLabels calls it once per valid point.
inline Label classifyBase(const Eigen::Vector3f& p, const GroundPlane* plane, float h_ground,
                          float robot_height, HeightReference reference) {
  // Eq. 6. The plane's presence stands for |theta| <= theta_max: the fitter only keeps
  // planes inside the horizontal prior.
  if (plane != nullptr) {
    const float delta = plane->signedDistance(p);
    if (std::abs(delta) <= h_ground) return Label::kGround;
    if (reference == HeightReference::kPlane) {
      if (delta > h_ground && delta <= robot_height) return Label::kObstacle;
      if (delta > robot_height) return Label::kAbove;
      return Label::kNoise;  // below the floor: multipath ghosts, reflections
    }
  }
  const float z = p.z();
  if (z > h_ground && z <= robot_height) return Label::kObstacle;
  if (z > robot_height) return Label::kAbove;
  return Label::kNoise;
}

/// The base stage (Eqs. 3-8): finds the global ground plane under the horizontal prior
/// |theta| <= theta_max (RANSAC or Ground Plane Fitting), refines it by least squares on
/// its inliers (Eq. 7), and labels every indexed point ground / obstacle / above / noise
/// (Eq. 6). Input: a cloud in base_link; indices = P_valid (the range-filtered points).
/// When no plane within max_incline exists, nothing is ground.
template <typename PointT>
class GroundPlaneFitter : public pcl::PCLBase<PointT> {
 public:
  using Ptr = pcl::shared_ptr<GroundPlaneFitter<PointT>>;
  using ConstPtr = pcl::shared_ptr<const GroundPlaneFitter<PointT>>;
  using PointCloud = pcl::PointCloud<PointT>;

  GroundPlaneFitter() = default;

  /// Takes h_ground, theta_max, H_robot and the plane-fitting knobs.
  void setParameters(const GreenSegParameters& parameters) { parameters_ = parameters; }
  const GreenSegParameters& getParameters() const { return parameters_; }
  void setMaxSurfaceHeight(double h_ground) { parameters_.max_surface_height = h_ground; }
  void setMaxIncline(double theta_max_degrees) { parameters_.max_incline = theta_max_degrees; }
  void setRobotHeight(double robot_height) { parameters_.robot_height = robot_height; }
  void setMethod(PlaneMethod method) { parameters_.plane_method = method; }
  void setHeightReference(HeightReference reference) { parameters_.height_reference = reference; }
  void setRansacSeed(std::uint32_t seed) { parameters_.ransac_seed = seed; }
  /// The adaptive stop's p (1 = every one of ransac_iterations hypotheses).
  void setRansacConfidence(double p) { parameters_.ransac_confidence = p; }
  /// Eq. 7 iterated on the subsample of the initial fit, then refitted once on all points
  /// (the real-time path): two passes over the frame instead of two per refit. Off by
  /// default: then the refits run on all points to their fixed point.
  void setRefineOnSample(bool on_sample) { refine_on_sample_ = on_sample; }

  /// Fits and refines the plane. `inliers` = P_ground^(0) = {|delta| <= h_ground} under the
  /// refined plane; `coefficients` = (n_x, n_y, n_z, d). Returns false (no inliers, empty
  /// coefficients) when no plane within max_incline exists.
  bool segment(pcl::PointIndices& inliers, pcl::ModelCoefficients& coefficients);

  /// Fits the plane (as segment) and writes the input with Eq. 6 labels: indexed points get
  /// their base label, every other point label 0. Organized input stays organized.
  void label(PointCloud& output);

  /// Writes the Eq. 6 labels of the indexed points into `cloud` in place (cloud must be
  /// the input or a copy of it), using the plane of the last segment(). Other labels are
  /// left alone.
  void applyLabels(PointCloud& cloud) const;

  bool planeFound() const { return plane_found_; }
  /// Hypotheses the last RANSAC search drew (0 for GPF): at most ransac_iterations, fewer
  /// when the adaptive stop was reached.
  int getRansacHypotheses() const { return ransac_hypotheses_; }
  const GroundPlane& getPlane() const { return plane_; }

 protected:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;

  /// Initial hypothesis before Eq. 7, on a fixed-stride subsample of the indices.
  bool fitRansac(const pcl::Indices& sample, GroundPlane& plane);
  bool fitGpf(const pcl::Indices& sample, GroundPlane& plane) const;
  bool withinIncline(const GroundPlane& plane) const;

 private:
  GreenSegParameters parameters_;
  GroundPlane plane_;
  bool plane_found_ = false;
  bool refine_on_sample_ = false;
  int ransac_hypotheses_ = 0;
  std::vector<float> sample_x_, sample_y_, sample_z_;  ///< RANSAC scratch, kept between frames
  pcl::Indices finite_, sample_, previous_;            ///< segment() scratch, likewise
};

}  // namespace pcl_greenseg
