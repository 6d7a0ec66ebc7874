#pragma once
// What Python sees of one segmented frame: the C++ result, kept alive by every array that
// views it (zero-copy where the layout allows).
#include <cstdint>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "pcl_greenseg/segmentation/greenseg_result.h"

namespace pcl_greenseg::python {

struct SegmentationResult {
  GreenSegResult result;
  std::vector<std::uint8_t> labels;  ///< greenseg values, one byte each (the cloud holds uint32)
  std::vector<pybind11::ssize_t> shape;  ///< (H, W) organized, (N,) otherwise

  /// Fills `labels` and `shape` from `result` (after compute()).
  void finish(bool organized);
};

/// Adds the SegmentationResult class with its array properties to `module`.
void bindSegmentationResult(pybind11::module_& module);

}  // namespace pcl_greenseg::python
