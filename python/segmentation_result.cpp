#include "segmentation_result.h"

#include <cstddef>
#include <string>

#include <pybind11/stl.h>

namespace py = pybind11;

namespace pcl_greenseg::python {

ResultBuffers ResultPool::take() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (free_.empty()) return ResultBuffers();
  ResultBuffers buffers = std::move(free_.back());
  free_.pop_back();
  return buffers;
}

void ResultPool::give(ResultBuffers&& buffers) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (free_.size() < kCapacity) free_.push_back(std::move(buffers));
}

SegmentationResult::~SegmentationResult() {
  if (const auto owner = pool.lock()) owner->give(std::move(static_cast<ResultBuffers&>(*this)));
}

void SegmentationResult::finish(bool organized) {
  const auto& cloud = *result.cloud;
  labels.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    labels[i] = static_cast<std::uint8_t>(cloud[i].label);
  shape.clear();
  if (organized && cloud.height > 1) {
    shape = {static_cast<py::ssize_t>(cloud.height), static_cast<py::ssize_t>(cloud.width)};
  } else {
    shape = {static_cast<py::ssize_t>(cloud.size())};
  }
}

namespace {

/// What a per-point array is when the method did not compute it (base, column_scan): empty.
template <typename T>
py::array empty() {
  return py::array_t<T>(py::ssize_t{0});
}

/// A read-only view of `count` numbers per point, `stride` bytes apart, starting at `first`
/// (unused when there are no points); its base is the result object, so the result lives as
/// long as the array. Empty when the array does not hold one entry per point (`points`).
template <typename T>
py::array view(const py::object& owner, const SegmentationResult& r, const void* first,
               std::size_t points, std::size_t stride, py::ssize_t count) {
  if (points != r.labels.size()) return empty<T>();
  std::vector<py::ssize_t> shape = r.shape;
  std::vector<py::ssize_t> strides;
  const auto point = static_cast<py::ssize_t>(stride);
  if (shape.size() == 2)
    strides = {shape[1] * point, point};
  else
    strides = {point};
  if (count > 1) {
    shape.push_back(count);
    strides.push_back(static_cast<py::ssize_t>(sizeof(T)));
  }
  py::array out(py::dtype::of<T>(), shape, strides, points == 0 ? nullptr : first, owner);
  py::detail::array_proxy(out.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return out;
}

}  // namespace

void bindSegmentationResult(py::module_& module) {
  py::class_<SegmentationResult>(module, "SegmentationResult",
                                 "One segmented frame. Arrays are read-only views of it.")
      .def_property_readonly(
          "labels",
          [](const py::object& self) {
            const auto& r = self.cast<const SegmentationResult&>();
            return view<std::uint8_t>(self, r, r.labels.data(), r.labels.size(), 1, 1);
          },
          "uint8 labels, (H, W) or (N,): 0 unknown, 1 ground, 2 obstacle, 3 above, 4 noise")
      .def_property_readonly(
          "points",
          [](const py::object& self) {
            const auto& r = self.cast<const SegmentationResult&>();
            const auto& cloud = *r.result.cloud;
            return view<float>(self, r, cloud.data(), cloud.size(), sizeof(pcl::PointXYZL), 3);
          },
          "float32 x y z in base_link, (H, W, 3) or (N, 3)")
      .def_property_readonly(
          "normals",
          [](const py::object& self) {
            const auto& r = self.cast<const SegmentationResult&>();
            const auto& n = *r.result.normals;
            return view<float>(self, r, n.data(), n.size(), sizeof(pcl::Normal), 3);
          },
          "float32 local normals m_i (Eq. 12) of base ground, NaN elsewhere")
      .def_property_readonly(
          "kappa",
          [](const py::object& self) {
            const auto& r = self.cast<const SegmentationResult&>();
            const auto& n = *r.result.normals;
            const void* first = n.empty() ? nullptr : &n[0].curvature;
            return view<float>(self, r, first, n.size(), sizeof(pcl::Normal), 1);
          },
          "float32 curvature kappa_i (Eq. 15), NaN where not computed")
      .def_property_readonly(
          "rho",
          [](const py::object& self) {
            const auto& r = self.cast<const SegmentationResult&>();
            const auto& rho = r.result.rho;
            return view<float>(self, r, rho.data(), rho.size(), sizeof(float), 1);
          },
          "float32 normal consistency rho_i (Eq. 13), NaN where not computed")
      .def_property_readonly(
          "neighbours",
          [](const py::object& self) {
            const auto& r = self.cast<const SegmentationResult&>();
            const auto& n = r.result.neighbours;
            return view<std::uint32_t>(self, r, n.data(), n.size(), sizeof(std::uint32_t), 1);
          },
          "uint32 |N_i| (Eq. 10), 0 where not computed")
      .def_property_readonly(
          "plane",
          [](const SegmentationResult& r) {
            py::array_t<double> plane(4);
            auto p = plane.mutable_unchecked<1>();
            for (int k = 0; k < 3; ++k) p(k) = r.result.plane.normal[k];
            p(3) = r.result.plane.d;
            return plane;
          },
          "the ground plane (nx, ny, nz, d), n . p + d = 0 in base_link")
      .def_property_readonly("plane_found",
                             [](const SegmentationResult& r) { return r.result.plane_found; })
      .def_property_readonly("method", [](const SegmentationResult& r) { return r.result.method; })
      .def_property_readonly("seed", [](const SegmentationResult& r) { return r.result.seed; })
      .def_property_readonly(
          "timings",
          [](const SegmentationResult& r) {
            py::dict timings;
            for (const auto& stage : r.result.timings) timings[py::str(stage.stage)] = stage.ms;
            timings["total"] = r.result.total_ms;
            return timings;
          },
          "milliseconds per stage and 'total'")
      .def("summary", [](const SegmentationResult& r) { return r.result.summary(); })
      .def("summary_json", [](const SegmentationResult& r) { return r.result.summaryJson(); })
      .def("__repr__", [](const SegmentationResult& r) {
        return "<pcl_greenseg.SegmentationResult " + r.result.summary() + ">";
      });
}

}  // namespace pcl_greenseg::python
