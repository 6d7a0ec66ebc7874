#pragma once
// Checked conversions from numpy arrays to what the library takes: a bad array raises a
// Python exception with one line, it never reaches the C++ code.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <Eigen/Geometry>

#include "pcl_greenseg/io/depth_image_io.h"

namespace pcl_greenseg::python {

/// The exception every failure of the module raises (a ValueError: the input was wrong).
void registerError(pybind11::module_& module);
[[noreturn]] void raise(const std::string& message);

/// An (H, W, 3) organized or (N, 3) unorganized array of float32 or float64 x y z, C-contiguous,
/// into `cloud` as a PointXYZ cloud (organized H x W, or N x 1; its buffer kept from call to
/// call). NaN points are kept (no data). Raises before `cloud` changes.
void toCloud(const pybind11::array& points, pcl::PointCloud<pcl::PointXYZ>& cloud);

/// A 4x4 homogeneous or 3x4 [R|t] camera -> base_link transform: finite, last row
/// (0, 0, 0, 1) for 4x4, R a rotation (validateRotation, as the extrinsics files).
Eigen::Isometry3f toExtrinsics(const pybind11::array& matrix);

/// An (H, W) uint16 C-contiguous depth image.
DepthImage toDepthImage(const pybind11::array& depth);

}  // namespace pcl_greenseg::python
