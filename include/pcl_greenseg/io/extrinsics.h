#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace pcl_greenseg {

/// camera (optical frame) -> base_link, p_base = R p_cam + t (Eq. 1).
using Extrinsics = Eigen::Isometry3d;

/// Checks that the linear part is a rotation: R^T R = I within `tolerance` (max abs
/// element) and det R = +1. Returns an empty string when valid, else one line.
std::string validateRotation(const Eigen::Matrix3d& rotation, double tolerance = 1e-3);

/// "m00,m01,m02,m03,m10,...,m23": 12 numbers, row-major [R|t].
bool parseTransform(const std::string& text, Extrinsics& out, std::string& error);

/// "x,y,z,roll,pitch,yaw": metres and degrees; R = Rz(yaw) Ry(pitch) Rx(roll) applied to the
/// camera *body* frame (x forward, y left, z up) followed by the fixed optical-to-body
/// rotation, so that x,y,z,0,0,0 is a camera looking along base_link +x, level.
/// Pitch is positive looking *down* (ROS convention: positive rotation about +y).
bool parseXyzRpy(const std::string& text, Extrinsics& out, std::string& error);
Extrinsics fromXyzRpy(double x, double y, double z, double roll_deg, double pitch_deg,
                      double yaw_deg);

/// A YAML (or JSON, which YAML parses) file with either
///   `matrix: [12 numbers]` (row-major [R|t]) or
///   `x: .. y: .. z: .. roll: .. pitch: .. yaw: ..` (metres, degrees).
bool loadExtrinsicsFile(const std::string& path, Extrinsics& out, std::string& error);
bool saveExtrinsicsFile(const std::string& path, const Extrinsics& extrinsics, std::string& error);

/// A table with one line per frame, "name r00 r01 r02 tx r10 ... tz" ('#' comments), as
/// shipped with the mOSD data (extrinsics_calibrated.txt). Keys are file names.
bool loadExtrinsicsTable(const std::string& path, std::map<std::string, Extrinsics>& out,
                         std::string& error);

}  // namespace pcl_greenseg
