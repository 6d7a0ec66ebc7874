// The pcl_greenseg Python module: the same pipeline, adapter, bag reader and evaluation as
// the C++ library and tools, in numpy terms (README "Python").
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "numpy_input.h"
#include "pcl_greenseg/common/process_heap.h"
#include "pcl_greenseg/evaluation/disagreement.h"
#include "pcl_greenseg/evaluation/evaluation.h"
#include "pcl_greenseg/io/depth_image_io.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/intrinsics_io.h"
#include "pcl_greenseg/io/parameters_io.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "pcl_greenseg/io/realsense_bag.h"
#include "pcl_greenseg/io/realsense_depth_adapter.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"
#include "segmentation_result.h"

namespace py = pybind11;
namespace gs = pcl_greenseg;
using gs::python::raise;

namespace {

/// A keyword value as YAML text: the tools' -<key> value, checked by the same parser.
/// numpy scalars count as the Python numbers they stand for (np.int64 is no int subclass,
/// np.float32 no float one), so a value taken out of an array passes as it is.
std::string yamlValue(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  // __index__: int and numpy's integers; __float__: float and numpy's floating types.
  if (py::hasattr(value, "__index__"))
    return py::repr(py::module_::import("operator").attr("index")(value)).cast<std::string>();
  if (py::hasattr(value, "__float__"))
    return py::repr(py::float_(py::reinterpret_borrow<py::object>(value))).cast<std::string>();
  raise("parameter values must be numbers, booleans or strings, not " +
        py::repr(py::type::of(value)).cast<std::string>());
}

/// profile (and realtime=True), then the YAML file `config`, then the keyword parameters
/// (YAML names).
gs::GreenSegParameters parameters(const std::string& profile,
                                  const std::optional<std::string>& config,
                                  const py::kwargs& keywords) {
  gs::Profile named = gs::Profile::kPaper;
  if (!gs::fromString(profile, named))
    raise("profile '" + profile + "' is not one of paper, field");
  gs::GreenSegParameters out = gs::profileParameters(named);
  // realtime=True: the tools' -realtime, on top of the profile and under the rest.
  if (keywords.contains("realtime") && keywords["realtime"].cast<bool>())
    out = gs::realTimeParameters(out);
  std::string error;
  if (config && !gs::loadParameters(*config, out, error)) raise(error);
  std::string yaml;
  for (const auto& [key, value] : keywords) {
    if (key.cast<std::string>() == "realtime") continue;
    yaml += key.cast<std::string>() + ": " + yamlValue(value) + "\n";
  }
  if (!yaml.empty() && !gs::parseParameters(yaml, out, error)) raise(error);
  return out;
}

gs::Method method(const std::string& name) {
  gs::Method out = gs::Method::kGreenSeg;
  if (!gs::fromString(name, out)) raise("method '" + name + "' is not one of " + gs::methodNames());
  return out;
}

gs::CameraIntrinsics intrinsicsFrom(const py::handle& object) {
  if (py::isinstance<gs::CameraIntrinsics>(object)) return object.cast<gs::CameraIntrinsics>();
  if (!py::isinstance<py::dict>(object))
    raise(
        "intrinsics must be a pcl_greenseg.Intrinsics or a dict with width, height, fx, fy, cx, "
        "cy");
  const auto d = object.cast<py::dict>();
  gs::CameraIntrinsics k;
  for (const char* key : {"width", "height", "fx", "fy", "cx", "cy"})
    if (!d.contains(key)) raise(std::string("intrinsics: missing '") + key + "'");
  k.width = d["width"].cast<std::uint32_t>();
  k.height = d["height"].cast<std::uint32_t>();
  k.fx = d["fx"].cast<double>();
  k.fy = d["fy"].cast<double>();
  k.cx = d["cx"].cast<double>();
  k.cy = d["cy"].cast<double>();
  if (d.contains("depth_scale")) k.depth_scale = d["depth_scale"].cast<double>();
  return k;
}

/// One pipeline kept between frames: what a stream should use (buffers reused).
class Pipeline {
 public:
  Pipeline(const std::string& profile, const std::string& method_name,
           const std::optional<py::array>& extrinsics, const std::optional<std::string>& config,
           const py::kwargs& keywords)
      : pipeline_(parameters(profile, config, keywords), method(method_name)) {
    if (extrinsics) pipeline_.setExtrinsics(gs::python::toExtrinsics(*extrinsics));
  }

  std::unique_ptr<gs::python::SegmentationResult> segment(
      const py::array& points, const std::optional<py::array>& extrinsics) {
    const auto frame = lockFrame();
    // Checked before anything changes: a bad matrix leaves the pipeline's mount as it was.
    const std::optional<Eigen::Isometry3f> mount =
        extrinsics ? std::optional(gs::python::toExtrinsics(*extrinsics)) : std::nullopt;
    gs::python::toCloud(points, input_cloud_);
    if (mount) pipeline_.setExtrinsics(*mount);
    return run(input_cloud_, points.ndim() == 3);
  }

  std::unique_ptr<gs::python::SegmentationResult> segmentDepth(const py::array& depth,
                                                               const py::handle& intrinsics) {
    const auto frame = lockFrame();
    adapter_.setIntrinsics(intrinsicsFrom(intrinsics));
    const gs::DepthImage image = gs::python::toDepthImage(depth);
    std::string error;
    if (!adapter_.convert(image, depth_cloud_, error)) raise(error);
    return run(depth_cloud_, true);
  }

  gs::GreenSegParameters getParameters() const { return pipeline_.getParameters(); }

  std::size_t prefault(std::size_t points) const {
    // The pipeline's first frame and segment()'s copy of the points.
    return gs::prefaultProcessHeap(pipeline_.firstFrameHeapBytes(points) +
                                   points * sizeof(pcl::PointXYZ));
  }

 private:
  /// One frame at a time, whichever Python thread calls: the GIL is released while a frame
  /// is segmented, and the pipeline's buffers and the input clouds here are one frame's.
  /// Waits without the GIL, which the thread holding the lock needs to finish its frame.
  std::unique_lock<std::mutex> lockFrame() {
    std::unique_lock<std::mutex> lock(frame_mutex_, std::defer_lock);
    const py::gil_scoped_release release;
    lock.lock();
    return lock;
  }

  std::unique_ptr<gs::python::SegmentationResult> run(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                                      bool organized) {
    auto out = std::make_unique<gs::python::SegmentationResult>(pool_->take(), pool_);
    try {
      py::gil_scoped_release release;  // other Python threads run while a frame is segmented
      pipeline_.compute(cloud, out->result);
    } catch (const std::exception& e) {
      raise(e.what());
    }
    out->finish(organized);
    return out;
  }

  std::mutex frame_mutex_;
  gs::GreenSegPipeline pipeline_;
  std::shared_ptr<gs::python::ResultPool> pool_ = std::make_shared<gs::python::ResultPool>();
  gs::RealSenseDepthAdapter adapter_;
  pcl::PointCloud<pcl::PointXYZ> input_cloud_;  ///< segment()'s points, buffer kept
  pcl::PointCloud<pcl::PointXYZ> depth_cloud_;
};

/// A .bag recording's depth frames, one at a time.
class BagReader {
 public:
  explicit BagReader(const std::string& path) {
    std::string error;
    if (!bag_.open(path, error)) raise(error);
  }
  gs::CameraIntrinsics intrinsics() const { return bag_.intrinsics(); }
  py::tuple next() {
    auto frame = std::make_unique<gs::DepthFrame>();
    std::string error;
    bool got = false;
    {
      py::gil_scoped_release release;
      got = bag_.next(*frame, error);
    }
    if (!got) {
      if (!error.empty()) raise(error);
      throw py::stop_iteration();
    }
    const auto height = static_cast<py::ssize_t>(frame->height);
    const auto width = static_cast<py::ssize_t>(frame->width);
    const std::uint16_t* data = frame->depth.data();
    const std::size_t index = frame->index;
    const double stamp = frame->timestamp.toSeconds();
    // The array owns the frame: no copy of the image.
    py::capsule owner(frame.release(), [](void* p) { delete static_cast<gs::DepthFrame*>(p); });
    py::array_t<std::uint16_t> depth({height, width}, data, owner);
    return py::make_tuple(index, stamp, depth);
  }

 private:
  gs::RealSenseBag bag_;
};

py::dict scores(const gs::ClassMetrics& m) {
  py::dict d;
  d["precision"] = m.precision;
  d["recall"] = m.recall;
  d["f1"] = m.f1;
  d["iou"] = m.iou;
  d["support"] = m.support;
  return d;
}

std::vector<std::uint32_t> labelValues(const py::array& array, const char* what) {
  if (array.dtype().kind() != 'u' && array.dtype().kind() != 'i')
    raise(std::string(what) + " labels must be an integer array");
  const auto values = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>(array);
  std::vector<std::uint32_t> out(static_cast<std::size_t>(values.size()));
  const std::int64_t* data = values.data();
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (data[i] < 0 || data[i] > 0xFFFFFFFFLL) raise(std::string(what) + " labels must be >= 0");
    out[i] = static_cast<std::uint32_t>(data[i]);
  }
  return out;
}

gs::TruthMap truthMap(const std::string& truth_map) {
  const auto map = gs::truthMapFromString(truth_map);
  if (!map) raise("unknown truth_map '" + truth_map + "' (greenseg, reference, groundfloor, mosd)");
  return *map;
}

gs::LabelScheme labelScheme(const std::string& label_scheme) {
  const auto scheme = gs::labelSchemeFromString(label_scheme);
  if (!scheme)
    raise("unknown label_scheme '" + label_scheme + "' (greenseg, reference, groundfloor)");
  return *scheme;
}

py::dict evaluate(const py::array& predicted, const py::array& truth, const std::string& truth_map,
                  const std::string& label_scheme) {
  const auto map = truthMap(truth_map);
  const auto scheme = labelScheme(label_scheme);
  gs::ConfusionMatrix matrix;
  std::string error;
  if (!gs::evaluateLabels(labelValues(truth, "truth"), labelValues(predicted, "predicted"), map,
                          scheme, matrix, error))
    raise(error);
  py::dict out;
  for (const gs::Label k : gs::kEvaluatedClasses)
    out[py::str(gs::toString(k))] = scores(matrix.metrics(k));
  out["mean"] = scores(matrix.mean());
  out["missed_obstacles"] = matrix.missedObstacleRate();
  out["points"] = matrix.total();
  py::array_t<std::uint64_t> confusion({gs::kNumLabels, gs::kNumLabels});
  auto c = confusion.mutable_unchecked<2>();
  for (std::uint32_t t = 0; t < gs::kNumLabels; ++t)
    for (std::uint32_t p = 0; p < gs::kNumLabels; ++p)
      c(t, p) = matrix.count(gs::labelFromValue(t), gs::labelFromValue(p));
  out["confusion"] = confusion;
  return out;
}

py::dict compare(const py::array& first, const py::array& second, const py::array& truth,
                 const std::string& truth_map, const std::string& label_scheme) {
  const auto map = truthMap(truth_map);
  const auto scheme = labelScheme(label_scheme);
  gs::Disagreement d;
  std::string error;
  if (!gs::compareLabellings(labelValues(truth, "truth"), labelValues(first, "first"),
                             labelValues(second, "second"), map, scheme, d, error))
    raise(error);
  py::dict out;
  out["compared"] = d.compared();
  out["differing"] = d.differing();
  out["agreement"] = d.agreement();
  out["first_right"] = d.firstRight();
  out["second_right"] = d.secondRight();
  out["neither_right"] = d.neitherRight();
  out["missed_by_first_only"] = d.missedByFirstOnly();
  out["missed_by_second_only"] = d.missedBySecondOnly();
  return out;
}

/// A PCD file's x y z as (H, W, 3) (organized) or (N, 3) float32, and its `field` as uint32
/// labels when it has one (None otherwise).
py::tuple readPcd(const std::string& path, const std::string& field) {
  gs::PCDCloud pcd;
  pcl::PointCloud<pcl::PointXYZL> cloud;
  std::string error;
  if (!gs::loadPCD(path, pcd, error) || !gs::toXYZL(pcd.blob, cloud, error)) raise(error);
  const bool organized = cloud.height > 1;
  std::vector<py::ssize_t> shape;
  if (organized)
    shape = {cloud.height, cloud.width, 3};
  else
    shape = {static_cast<py::ssize_t>(cloud.size()), 3};
  py::array_t<float> points(shape);
  float* out = points.mutable_data();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    out[3 * i] = cloud[i].x;
    out[3 * i + 1] = cloud[i].y;
    out[3 * i + 2] = cloud[i].z;
  }
  std::vector<std::uint32_t> labels;
  if (!gs::readLabelField(pcd.blob, field, labels, error))
    return py::make_tuple(points, py::none());
  shape.pop_back();
  py::array_t<std::uint32_t> label_array(shape);
  std::copy(labels.begin(), labels.end(), label_array.mutable_data());
  return py::make_tuple(points, label_array);
}

py::array_t<std::uint16_t> loadDepth(const std::string& path) {
  gs::DepthImage image;
  std::string error;
  if (!gs::loadDepthImage(path, image, error)) raise(error);
  py::array_t<std::uint16_t> out(
      {static_cast<py::ssize_t>(image.height), static_cast<py::ssize_t>(image.width)});
  std::copy(image.data.begin(), image.data.end(), out.mutable_data());
  return out;
}

py::array_t<double> loadExtrinsics(const std::string& path) {
  gs::Extrinsics pose;
  std::string error;
  if (!gs::loadExtrinsicsFile(path, pose, error)) raise(error);
  py::array_t<double> out({4, 4});
  auto m = out.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = pose.matrix()(r, c);
  return out;
}

}  // namespace

PYBIND11_MODULE(pcl_greenseg, m) {
  m.doc() = "GreenSeg ground segmentation (pcl_greenseg) on numpy arrays.";
  gs::python::registerError(m);
  gs::python::bindSegmentationResult(m);
  m.attr("UNKNOWN") = 0;
  m.attr("GROUND") = 1;
  m.attr("OBSTACLE") = 2;
  m.attr("ABOVE") = 3;
  m.attr("NOISE") = 4;

  py::class_<gs::CameraIntrinsics>(m, "Intrinsics", "Pinhole intrinsics of a depth image.")
      .def(py::init<>())
      .def_readwrite("width", &gs::CameraIntrinsics::width)
      .def_readwrite("height", &gs::CameraIntrinsics::height)
      .def_readwrite("fx", &gs::CameraIntrinsics::fx)
      .def_readwrite("fy", &gs::CameraIntrinsics::fy)
      .def_readwrite("cx", &gs::CameraIntrinsics::cx)
      .def_readwrite("cy", &gs::CameraIntrinsics::cy)
      .def_readwrite("depth_scale", &gs::CameraIntrinsics::depth_scale)
      .def("__repr__", [](const gs::CameraIntrinsics& k) { return gs::toJson(k); });
  m.def(
      "load_intrinsics",
      [](const std::string& path) {
        gs::CameraIntrinsics k;
        std::string error;
        if (!gs::loadIntrinsics(path, k, error)) raise(error);
        return k;
      },
      py::arg("path"), "Intrinsics from a JSON / YAML file (the tools' -intrinsics).");

  py::class_<Pipeline>(
      m, "Pipeline",
      "A pipeline kept from frame to frame (buffers reused: use it for streams). Threads may\n"
      "share one: it segments one frame at a time (others wait, without the GIL).\n"
      "Keywords: the parameter names of config/greenseg_default.yaml; realtime=True\n"
      "starts from the real-time path (the tools' -realtime).")
      .def(py::init<const std::string&, const std::string&, const std::optional<py::array>&,
                    const std::optional<std::string>&, const py::kwargs&>(),
           py::arg("profile") = "paper", py::arg("method") = "greenseg",
           py::arg("extrinsics") = py::none(), py::arg("config") = py::none())
      .def("segment", &Pipeline::segment, py::arg("points"), py::arg("extrinsics") = py::none(),
           "Segments an (H, W, 3) or (N, 3) float array (camera frame with extrinsics, else "
           "base_link). extrinsics: a new camera -> base_link mount for this frame and the "
           "next ones (a camera that moves), buffers kept.")
      .def("segment_depth", &Pipeline::segmentDepth, py::arg("depth"), py::arg("intrinsics"),
           "Segments a 16-bit depth image through the RealSense adapter.")
      .def("prefault", &Pipeline::prefault, py::arg("points"),
           "After prepare_heap(): faults in now the memory a first frame of this many points "
           "takes, so that the first frame does not pay for it (docs/speed.md, \"First "
           "frames\"). Returns the bytes (0 on a heap prepare_heap() did not prepare).")
      .def_property_readonly("parameters",
                             [](const Pipeline& p) { return gs::toYaml(p.getParameters()); });

  m.def(
      "segment",
      [](const py::array& points, const std::optional<py::array>& extrinsics,
         const std::string& profile, const std::string& method_name,
         const std::optional<std::string>& config, const py::kwargs& keywords) {
        return Pipeline(profile, method_name, extrinsics, config, keywords)
            .segment(points, std::nullopt);
      },
      py::arg("points"), py::arg("extrinsics") = py::none(), py::kw_only(),
      py::arg("profile") = "paper", py::arg("method") = "greenseg", py::arg("config") = py::none(),
      "One frame: Pipeline(...).segment(points).");
  m.def(
      "segment_depth",
      [](const py::array& depth, const py::handle& intrinsics,
         const std::optional<py::array>& extrinsics, const std::string& profile,
         const std::string& method_name, const std::optional<std::string>& config,
         const py::kwargs& keywords) {
        return Pipeline(profile, method_name, extrinsics, config, keywords)
            .segmentDepth(depth, intrinsics);
      },
      py::arg("depth"), py::arg("intrinsics"), py::arg("extrinsics") = py::none(), py::kw_only(),
      py::arg("profile") = "paper", py::arg("method") = "greenseg", py::arg("config") = py::none(),
      "One depth image: Pipeline(...).segment_depth(depth, intrinsics).");

  py::class_<BagReader>(m, "BagReader",
                        "A RealSense .bag: iterate for (index, timestamp_s, depth uint16 (H, W)).")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("intrinsics", &BagReader::intrinsics)
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", &BagReader::next);

  m.def("prepare_heap", &gs::prepareProcessHeap,
        "Prepares this process's heap for frames as every pcl_greenseg tool does (freed "
        "buffers stay for the next frame; the heap grows once by 256 MiB of address space "
        "advised for transparent huge pages). Call once, before the frames are read: the first "
        "frames then pay fewer page faults (docs/speed.md: 12-56 ms instead of 72 for a "
        "first 640x480 decimated frame). True when the huge-page advice was taken. Changes "
        "the whole process's malloc settings; PCL_GREENSEG_PLAIN_HEAP=1 makes it a no-op.");
  m.def("read_pcd", &readPcd, py::arg("path"), py::arg("field") = "label",
        "(points float32 (H, W, 3) or (N, 3), labels uint32 or None) of a PCD file.");
  m.def("load_depth_image", &loadDepth, py::arg("path"),
        "A 16-bit PNG or TIFF depth image as uint16 (H, W).");
  m.def("load_extrinsics", &loadExtrinsics, py::arg("path"),
        "camera -> base_link as a 4x4 matrix, from the tools' -extrinsics_file formats.");
  m.def("evaluate", &evaluate, py::arg("predicted"), py::arg("truth"),
        py::arg("truth_map") = "greenseg", py::arg("label_scheme") = "greenseg",
        "Eqs. 22-25 as pcl_greenseg_eval computes them: per class and mean precision, recall, "
        "F1, IoU, the missed-obstacle rate and the 5x5 confusion matrix.");
  m.def("compare", &compare, py::arg("first"), py::arg("second"), py::arg("truth"),
        py::arg("truth_map") = "greenseg", py::arg("label_scheme") = "greenseg",
        "Two labellings of one frame where they differ (pcl_greenseg_eval -versus): points "
        "compared and differing, whose label the truth is (first, second, neither), and the "
        "truth obstacles each alone calls ground.");
}
