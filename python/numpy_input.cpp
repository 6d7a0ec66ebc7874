#include "numpy_input.h"

#include "pcl_greenseg/common/process_heap.h"
#include "pcl_greenseg/io/extrinsics.h"

#include <cmath>
#include <cstring>
#include <string>

namespace py = pybind11;

namespace pcl_greenseg::python {

namespace {

PyObject* error_type = nullptr;

std::string shapeText(const py::array& array) {
  std::string text = "(";
  for (py::ssize_t k = 0; k < array.ndim(); ++k)
    text += (k ? ", " : "") + std::to_string(array.shape(k));
  return text + (array.ndim() == 1 ? ",)" : ")");
}

bool contiguous(const py::array& array) { return (array.flags() & py::array::c_style) != 0; }

template <typename Real>
void fill(const py::array& points, pcl::PointCloud<pcl::PointXYZ>& cloud) {
  const auto* data = static_cast<const Real*>(points.data());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    cloud[i].x = static_cast<float>(data[3 * i]);
    cloud[i].y = static_cast<float>(data[3 * i + 1]);
    cloud[i].z = static_cast<float>(data[3 * i + 2]);
  }
}

}  // namespace

void registerError(py::module_& module) {
  static py::exception<std::runtime_error> error(module, "Error", PyExc_ValueError);
  error_type = error.ptr();
  module.attr("Error").attr("__doc__") =
      "Raised with the same one-line message the pcl_greenseg tools print.";
}

void raise(const std::string& message) {
  PyErr_SetString(error_type != nullptr ? error_type : PyExc_ValueError, message.c_str());
  throw py::error_already_set();
}

void toCloud(const py::array& points, pcl::PointCloud<pcl::PointXYZ>& cloud) {
  const bool organized = points.ndim() == 3;
  if (!(organized || points.ndim() == 2) || points.shape(points.ndim() - 1) != 3)
    raise("points must have shape (H, W, 3) or (N, 3), not " + shapeText(points));
  const bool is_float = py::isinstance<py::array_t<float>>(points);
  const bool is_double = py::isinstance<py::array_t<double>>(points);
  if (!is_float && !is_double)
    raise("points must be float32 or float64, not " + std::string(py::str(points.dtype())));
  if (!contiguous(points)) raise("points must be C-contiguous (numpy.ascontiguousarray)");
  const auto count = static_cast<std::size_t>(points.size() / 3);
  reserveOnHugePages(cloud.points, count);  // a stream's first frame: few page faults
  if (organized) {
    cloud.resize(static_cast<std::uint32_t>(points.shape(1)),
                 static_cast<std::uint32_t>(points.shape(0)));
  } else {
    cloud.resize(static_cast<std::size_t>(points.shape(0)));
  }
  if (is_float)
    fill<float>(points, cloud);
  else
    fill<double>(points, cloud);
  cloud.is_dense = false;
}

Eigen::Isometry3f toExtrinsics(const py::array& matrix) {
  const bool shaped =
      matrix.ndim() == 2 && (matrix.shape(0) == 4 || matrix.shape(0) == 3) && matrix.shape(1) == 4;
  if (!shaped) raise("extrinsics must be 4x4 or 3x4 [R|t], not " + shapeText(matrix));
  const auto values = py::array_t<double, py::array::c_style | py::array::forcecast>(matrix);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (py::ssize_t r = 0; r < matrix.shape(0); ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = values.at(r, c);
  if (!m.allFinite()) raise("extrinsics must be finite");
  if (matrix.shape(0) == 4 && (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    raise("extrinsics: the last row of a 4x4 transform must be 0 0 0 1");
  // The check (and message) every extrinsics reader of the library applies.
  if (const std::string problem = validateRotation(m.topLeftCorner<3, 3>()); !problem.empty())
    raise("extrinsics: " + problem);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.matrix() = m;
  return pose.cast<float>();
}

DepthImage toDepthImage(const py::array& depth) {
  if (depth.ndim() != 2) raise("depth must have shape (H, W), not " + shapeText(depth));
  if (!py::isinstance<py::array_t<std::uint16_t>>(depth))
    raise("depth must be uint16 (the sensor's units), not " + std::string(py::str(depth.dtype())));
  if (!contiguous(depth)) raise("depth must be C-contiguous (numpy.ascontiguousarray)");
  DepthImage image;
  image.width = static_cast<std::uint32_t>(depth.shape(1));
  image.height = static_cast<std::uint32_t>(depth.shape(0));
  image.data.resize(static_cast<std::size_t>(image.width) * image.height);
  if (!image.data.empty())
    std::memcpy(image.data.data(), depth.data(), image.data.size() * sizeof(std::uint16_t));
  return image;
}

}  // namespace pcl_greenseg::python
