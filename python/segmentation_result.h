#pragma once
// What Python sees of one segmented frame: the C++ result, kept alive by every array that
// views it (zero-copy where the layout allows).
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "pcl_greenseg/segmentation/greenseg_result.h"

namespace pcl_greenseg::python {

/// The buffers of one frame's result: the C++ result and the labels as bytes.
struct ResultBuffers {
  GreenSegResult result;
  std::vector<std::uint8_t> labels;  ///< greenseg values, one byte each (the cloud holds uint32)
};

/// The buffers of a Pipeline's results whose Python objects are gone, for its next frames: a
/// stream (`r = p.segment(x)` in a loop) then reuses two results' buffers, as the C++
/// pipeline reuses one, instead of a new result's arrays and fresh pages every frame. A
/// result goes back only when Python frees it, which its arrays (views whose base it is)
/// prevent while any lives.
class ResultPool {
 public:
  /// Buffers from a freed result, or new ones.
  ResultBuffers take();
  /// Keeps `buffers` unless kCapacity are kept already.
  void give(ResultBuffers&& buffers);

 private:
  static constexpr std::size_t kCapacity = 2;  ///< the result held and the one being made
  std::mutex mutex_;
  std::vector<ResultBuffers> free_;
};

struct SegmentationResult : ResultBuffers {
  std::vector<pybind11::ssize_t> shape;  ///< (H, W) organized, (N,) otherwise
  std::weak_ptr<ResultPool> pool;        ///< where the buffers go when Python frees this

  SegmentationResult() = default;
  SegmentationResult(ResultBuffers&& buffers, std::weak_ptr<ResultPool> owner)
      : ResultBuffers(std::move(buffers)), pool(std::move(owner)) {}
  SegmentationResult(const SegmentationResult&) = delete;
  SegmentationResult& operator=(const SegmentationResult&) = delete;
  ~SegmentationResult();

  /// Fills `labels` and `shape` from `result` (after compute()).
  void finish(bool organized);
};

/// Adds the SegmentationResult class with its array properties to `module`.
void bindSegmentationResult(pybind11::module_& module);

}  // namespace pcl_greenseg::python
