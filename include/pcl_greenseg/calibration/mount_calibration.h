#pragma once

#include <cstddef>
#include <string>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/segmentation/ground_plane.h"

namespace pcl_greenseg {

/// The camera mount seen from the floor: what MountCalibration::estimate returns.
struct MountEstimate {
  double height_m = 0.0;   ///< camera centre above the floor plane
  double pitch_deg = 0.0;  ///< fromXyzRpy convention: > 0 looks down
  double roll_deg = 0.0;
  /// fromXyzRpy(x, y, height, roll, pitch, yaw), x y yaw as given by setUnobservable.
  Extrinsics camera_to_base = Extrinsics::Identity();
  /// n^T p + d = 0 in the optical frame with n pointing up (towards the camera), so that
  /// d = height_m. (Unlike the base_link planes of the other stages, n_z is usually < 0.)
  GroundPlane floor_in_camera;
  std::size_t floor_points = 0;  ///< points of the final least-squares fit, all frames
  double rms_m = 0.0;            ///< their RMS distance to floor_in_camera
  std::size_t frames = 0;        ///< frames pooled
  int iterations = 0;            ///< base-stage fits run (one per guess)
  bool converged = false;        ///< the last guess reproduced the previous floor points
};

/// Camera height, pitch and roll above the floor from frames in the camera's optical frame
/// (x right, y down, z forward) in which the floor is visible. Yaw and the x/y offset on the
/// robot cannot be seen from a plane; they are taken from the user (default 0).
///
/// Each iteration brings the pooled frames into base_link with the current guess (Eq. 1),
/// finds the floor with the base stage (GroundPlaneFitter: the horizontal prior of Eq. 4
/// around the guess's up, band h_ground, Eq. 7 refit), and refits its inliers by least
/// squares in the optical frame inside a tighter band (setRefitBand), so that the lower
/// parts of objects and ghosts just below the floor, both inside h_ground, do not tilt it.
/// The refitted plane gives the next guess; it stops when the base stage returns the same
/// floor points twice (then the next estimate would be identical). Frames of a camera that
/// did not move pool their points into one fit. Deterministic: RANSAC runs with the
/// parameters' fixed seed.
class MountCalibration {
 public:
  using Ptr = pcl::shared_ptr<MountCalibration>;
  using ConstPtr = pcl::shared_ptr<const MountCalibration>;

  MountCalibration() = default;

  /// Takes h_ground, theta_max (the prior around the guess), the plane-fitting knobs and the
  /// distance filters (min/max_distance_filtered, distance_reference; d_min is not applied:
  /// the floor right below the robot is the best-measured part of it).
  void setParameters(const GreenSegParameters& parameters) { parameters_ = parameters; }
  const GreenSegParameters& getParameters() const { return parameters_; }

  /// Where the search starts; default the paper's mount, 0.5 m up, 30 deg down, no roll.
  void setInitialGuess(double height_m, double pitch_deg, double roll_deg);
  /// Forward and lateral offset of the camera in base_link and its yaw (default 0).
  void setUnobservable(double x_m, double y_m, double yaw_deg);
  /// Half-width of the least-squares refit band around the floor [m] (default 0.02).
  void setRefitBand(double band_m) { refit_band_ = band_m; }
  double getRefitBand() const { return refit_band_; }
  /// Fewer floor points in the final fit is "no floor" (default 1000).
  void setMinFloorPoints(std::size_t count) { min_floor_points_ = count; }
  /// Most base-stage fits, one per guess (default 4).
  void setMaxIterations(int iterations) { max_iterations_ = iterations; }

  /// Adds a frame of the same, unmoved camera (its finite points are copied).
  template <typename PointT>
  void addFrame(const pcl::PointCloud<PointT>& optical_cloud);
  void clearFrames();
  std::size_t frameCount() const { return frames_; }

  /// False with one line in `error` (no frame, too few points within the distance limits,
  /// no floor within max_incline of the guess, the floor above the camera, too few floor
  /// points, invalid settings); `out` is only written on success.
  bool estimate(MountEstimate& out, std::string& error) const;

 private:
  /// One-line problem with the settings, or empty.
  std::string checkSettings() const;

  GreenSegParameters parameters_;
  double height_guess_ = 0.5, pitch_guess_ = 30.0, roll_guess_ = 0.0;
  double x_ = 0.0, y_ = 0.0, yaw_ = 0.0;
  double refit_band_ = 0.02;
  std::size_t min_floor_points_ = 1000;
  int max_iterations_ = 4;
  pcl::PointCloud<pcl::PointXYZL> pooled_;  ///< finite points of every frame, optical frame
  std::size_t frames_ = 0;
};

}  // namespace pcl_greenseg
