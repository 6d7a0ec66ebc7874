#include "pcl_greenseg/calibration/impl/mount_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "pcl_greenseg/segmentation/ground_plane_fitter.h"

namespace pcl_greenseg {

namespace {

constexpr double kRadiansToDegrees = 180.0 / M_PI;
/// Least-squares refits inside the band before it must have settled (it takes 2-3).
constexpr int kMaxRefits = 20;

std::string formatMount(double height_m, double pitch_deg, double roll_deg) {
  std::ostringstream text;
  text << "height " << height_m << " m, pitch " << pitch_deg << " deg, roll " << roll_deg << " deg";
  return text.str();
}

/// The distance Table 2's limits apply to, in the optical frame: camera depth is z there.
float cameraDistance(const pcl::PointXYZL& p, DistanceReference reference) {
  return reference == DistanceReference::kRange ? p.getVector3fMap().norm() : p.z;
}

/// Eq. 7 restricted to the points of `candidates` within `band` of the plane, repeated
/// until that set stops changing. The plane is updated in place.
bool refitInBand(const pcl::PointCloud<pcl::PointXYZL>& cloud, const pcl::Indices& candidates,
                 float band, GroundPlane& plane, pcl::Indices& inliers) {
  if (!fitPlaneLeastSquares(cloud, candidates, plane)) return false;
  pcl::Indices previous;
  Eigen::Vector3d inlier_sum;
  for (int k = 0; k < kMaxRefits; ++k) {
    planeInliers(cloud, candidates, plane, band, inliers, &inlier_sum);
    if (inliers == previous) return true;
    if (!fitPlaneLeastSquares(cloud, inliers, plane, &inlier_sum)) return false;
    previous.swap(inliers);
  }
  planeInliers(cloud, candidates, plane, band, inliers);
  return true;
}

}  // namespace

void MountCalibration::setInitialGuess(double height_m, double pitch_deg, double roll_deg) {
  height_guess_ = height_m;
  pitch_guess_ = pitch_deg;
  roll_guess_ = roll_deg;
}

void MountCalibration::setUnobservable(double x_m, double y_m, double yaw_deg) {
  x_ = x_m;
  y_ = y_m;
  yaw_ = yaw_deg;
}

void MountCalibration::clearFrames() {
  pooled_.clear();
  frames_ = 0;
}

std::string MountCalibration::checkSettings() const {
  std::string error = validate(parameters_);
  if (!error.empty()) return error;
  const double values[] = {height_guess_, pitch_guess_, roll_guess_, x_, y_, yaw_};
  for (const double v : values)
    if (!std::isfinite(v)) return "the initial guess and x, y, yaw must be finite numbers";
  if (!(std::abs(pitch_guess_) < 90.0))
    return "the pitch guess must lie strictly between -90 and 90 deg";
  if (!(refit_band_ > 0.0 && std::isfinite(refit_band_)))
    return "the refit band must be a positive number of metres";
  if (max_iterations_ < 1) return "at least one iteration is needed";
  return "";
}

bool MountCalibration::estimate(MountEstimate& out, std::string& error) const {
  error = checkSettings();
  if (!error.empty()) return false;
  if (frames_ == 0) {
    error = "no frame to calibrate from";
    return false;
  }
  // P_valid without Eq. 2's d_min (see setParameters), taken once: it does not depend on
  // the mount, since the limits apply to camera depth or range.
  auto optical = pcl::make_shared<pcl::PointCloud<pcl::PointXYZL>>();
  const auto lo = static_cast<float>(parameters_.min_distance_filtered);
  const auto hi = static_cast<float>(parameters_.max_distance_filtered);
  for (const auto& p : pooled_) {
    const float distance = cameraDistance(p, parameters_.distance_reference);
    if (distance >= lo && distance <= hi) optical->push_back(p);
  }
  const std::size_t needed = std::max<std::size_t>(min_floor_points_, 3);
  if (optical->size() < needed) {
    std::ostringstream text;
    text << "only " << optical->size() << " points within the distance limits [" << lo << ", " << hi
         << "] m in " << frames_ << " frame(s), need at least " << needed;
    error = text.str();
    return false;
  }

  auto base = pcl::make_shared<pcl::PointCloud<pcl::PointXYZL>>(*optical);
  GroundPlaneFitter<pcl::PointXYZL> fitter;
  fitter.setParameters(parameters_);
  fitter.setInputCloud(base);
  double height = height_guess_, pitch = pitch_guess_, roll = roll_guess_;
  const std::string initial = formatMount(height, pitch, roll);
  const Eigen::Vector3d up_initial =
      fromXyzRpy(x_, y_, height, roll, pitch, yaw_).linear().row(2).transpose();
  MountEstimate result;
  pcl::PointIndices floor, previous_floor;
  pcl::ModelCoefficients coefficients;
  pcl::Indices tight;
  for (int iteration = 1; iteration <= max_iterations_; ++iteration) {
    const Extrinsics guess = fromXyzRpy(x_, y_, height, roll, pitch, yaw_);
    const Eigen::Isometry3f to_base = guess.cast<float>();
    for (std::size_t i = 0; i < optical->size(); ++i)
      (*base)[i].getVector3fMap() = to_base * (*optical)[i].getVector3fMap();  // Eq. 1
    if (!fitter.segment(floor, coefficients)) {
      std::ostringstream text;
      text << "no floor within max_incline " << parameters_.max_incline
           << " deg of the guessed mount (" << formatMount(height, pitch, roll) << ")";
      if (iteration > 1) text << ", reached in " << iteration - 1 << " fits from " << initial;
      error = text.str();
      return false;
    }
    // The base stage's inliers, refitted where they are measured: the optical frame.
    GroundPlane plane;
    if (!refitInBand(*optical, floor.indices, static_cast<float>(refit_band_), plane, tight)) {
      error = "the floor points have no unique plane";
      return false;
    }
    // Orient n up: the guess's up in the optical frame is the third row of R.
    const Eigen::Vector3d up_guess = guess.linear().row(2).transpose();
    Eigen::Vector3d n = plane.normal.cast<double>();
    double d = plane.d;
    if (n.dot(up_guess) < 0.0) n = -n, d = -d;
    if (!(d > 0.0)) {
      error =
          "the plane found is not below the camera (a ceiling or a wall?) with the guessed "
          "mount (" +
          formatMount(height, pitch, roll) + ")";
      return false;
    }
    // The prior is the user's: re-centring it on each new guess must not walk the floor
    // further than max_incline from the initial guess (onto a ramp, a desk, a wall).
    const double drift = std::acos(std::clamp(n.dot(up_initial), -1.0, 1.0)) * kRadiansToDegrees;
    if (drift > parameters_.max_incline) {
      std::ostringstream text;
      text << "the plane found after " << iteration << " fits is " << drift
           << " deg from the initial guess's up, more than max_incline " << parameters_.max_incline
           << " deg: no floor near the guessed mount (" << initial << ")";
      error = text.str();
      return false;
    }
    // Up in the optical frame is (-cos p sin r, -cos p cos r, -sin p) for fromXyzRpy's R.
    height = d;
    pitch = std::asin(std::clamp(-n.z(), -1.0, 1.0)) * kRadiansToDegrees;
    roll = std::atan2(-n.x(), -n.y()) * kRadiansToDegrees;
    result.floor_in_camera.normal = n.cast<float>();
    result.floor_in_camera.d = static_cast<float>(d);
    result.iterations = iteration;
    // Same base-stage floor as last time: the next estimate would be this one again.
    result.converged = iteration > 1 && floor.indices == previous_floor.indices;
    if (result.converged) break;
    previous_floor.indices.swap(floor.indices);
  }
  if (tight.size() < needed) {
    std::ostringstream text;
    text << "only " << tight.size() << " floor points within " << refit_band_
         << " m of the floor, need at least " << needed;
    error = text.str();
    return false;
  }
  double sum_squares = 0.0;
  for (const auto i : tight) {
    const double delta = result.floor_in_camera.signedDistance((*optical)[i].getVector3fMap());
    sum_squares += delta * delta;
  }
  result.height_m = height;
  result.pitch_deg = pitch;
  result.roll_deg = roll;
  result.camera_to_base = fromXyzRpy(x_, y_, height, roll, pitch, yaw_);
  result.floor_points = tight.size();
  result.rms_m = std::sqrt(sum_squares / static_cast<double>(tight.size()));
  result.frames = frames_;
  out = result;
  return true;
}

template void MountCalibration::addFrame<pcl::PointXYZ>(const pcl::PointCloud<pcl::PointXYZ>&);
template void MountCalibration::addFrame<pcl::PointXYZRGB>(
    const pcl::PointCloud<pcl::PointXYZRGB>&);
template void MountCalibration::addFrame<pcl::PointXYZL>(const pcl::PointCloud<pcl::PointXYZL>&);
template void MountCalibration::addFrame<pcl::PointXYZRGBL>(
    const pcl::PointCloud<pcl::PointXYZRGBL>&);

}  // namespace pcl_greenseg
