#pragma once

#include <cstdint>
#include <string>

#include "pcl_greenseg/io/camera_intrinsics.h"

namespace pcl_greenseg {

/// Reads depth-camera intrinsics from the forms users have; the form is recognised from the
/// content, not the file name. Every result passes CameraIntrinsics::validate().
///
/// (a) ROS camera_info YAML, as camera_calibration / camera_info_manager write it:
///       image_width: 640
///       image_height: 480
///       camera_name: depth                      # optional, ignored
///       camera_matrix: {rows: 3, cols: 3, data: [fx, 0, cx, 0, fy, cy, 0, 0, 1]}
///       distortion_model: plumb_bob             # optional, missing = none
///       distortion_coefficients: {rows: 1, cols: 5, data: [k1, k2, p1, p2, k3]}
///       rectification_matrix: ...               # optional, ignored
///       projection_matrix: ...                  # optional, ignored
///       depth_scale: 0.001                      # optional extension (camera_info has no
///                                               # depth units), default 0.001
///     distortion_model: plumb_bob or brown_conrady -> kBrownConrady; inverse_brown_conrady or
///     modified_brown_conrady -> kInverseBrownConrady; none or "" -> kNone. Recognised by any
///     of the keys image_width, image_height, camera_matrix, distortion_model.
///
/// (b) this library's JSON (YAML with the same keys works too):
///       {"width": 640, "height": 480,           // pixels, required
///        "fx": 390.431, "fy": 390.431,          // focal lengths [px], required
///        "cx": 331.388, "cy": 242.187,          // principal point [px], required; (0, 0) is
///                                               // the centre of the top-left pixel
///        "model": "brown_conrady",              // optional: none (default), brown_conrady,
///                                               // inverse_brown_conrady, modified_brown_conrady
///        "coeffs": [0, 0, 0, 0, 0],             // optional: k1 k2 p1 p2 k3, default zeros
///        "depth_scale": 0.001}                  // optional: metres per depth unit
///
/// (c) XML (a tiny dedicated reader: elements, attributes and comments, no entities):
///     - OpenCV FileStorage (<opencv_storage>): the IR camera of a CAPE calibration
///       (IR_intrinsic_params, IR_distortion_coefficients) or OpenCV's calibration sample
///       (camera_matrix, distortion_coefficients, image_width, image_height). Coefficients
///       are OpenCV's forward model -> kBrownConrady.
///     - PCL's intrinsics.xml (the <depth> element: focal_length_x/_y, principal_point_x/_y,
///       z_multiplication_factor -> depth_scale), pinhole.
///     These seldom record the image size; see the overload with width and height.
///
/// Unknown keys, repeated keys, wrong types (a string or a list where a number belongs),
/// missing required keys, a non-zero skew, coefficients with model none and values failing
/// validate() are errors: false, with one line in `error` naming the file and the key.
bool loadIntrinsics(const std::string& path, CameraIntrinsics& out, std::string& error);

/// Same, for a caller that knows the image size (e.g. from the depth image): files that do
/// not record it take width x height, files that do must agree with it.
bool loadIntrinsics(const std::string& path, std::uint32_t width, std::uint32_t height,
                    CameraIntrinsics& out, std::string& error);

/// Writes form (b), every key, through a temporary file and rename. Refuses intrinsics that
/// fail validate(), so that every written file loads back.
bool saveIntrinsicsJson(const std::string& path, const CameraIntrinsics& intrinsics,
                        std::string& error);

/// Form (b) as text (what saveIntrinsicsJson writes).
std::string toJson(const CameraIntrinsics& intrinsics);

}  // namespace pcl_greenseg
