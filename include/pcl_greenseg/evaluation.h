#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "pcl_greenseg/labels.h"

namespace pcl_greenseg {

/// Per-class scores of Eqs. 22-25. Values are NaN where the denominator is zero.
struct ClassMetrics {
  std::uint64_t tp = 0, fp = 0, fn = 0;
  std::uint64_t support = 0;  ///< truth points of this class
  double precision = 0.0;     ///< Eq. 22
  double recall = 0.0;        ///< Eq. 23
  double f1 = 0.0;            ///< Eq. 24
  double iou = 0.0;           ///< Eq. 25
};

/// Counts (truth, predicted) pairs over the five label values; micro-averaging over frames
/// is adding matrices. Truth kUnknown means "not in D_GT" and is never counted.
class ConfusionMatrix {
 public:
  void add(Label truth, Label predicted, std::uint64_t count = 1);
  ConfusionMatrix& operator+=(const ConfusionMatrix& other);
  std::uint64_t count(Label truth, Label predicted) const;
  std::uint64_t total() const;

  /// Scores of one of the four classes (ground, obstacle, above, noise). A truth point
  /// predicted kUnknown is a false negative of its class.
  ClassMetrics metrics(Label k) const;

  /// Means over the classes that have truth support (classes absent from the truth have
  /// undefined recall and are left out, so a two-class dataset averages two classes).
  ClassMetrics mean() const;

  /// Share of truth obstacle points predicted ground: the costly error for a robot.
  double missedObstacleRate() const;

 private:
  std::array<std::array<std::uint64_t, kNumLabels>, kNumLabels> counts_{};
};

/// Maps a dataset's raw truth values onto the four classes; nullopt = ignore the point.
using TruthMap = std::function<std::optional<Label>(std::uint32_t)>;

/// Presets: "greenseg", "reference", "groundfloor" (decode the scheme; unknown ignored) and
/// "mosd" (0 ignored, 1-9 ground = the support plane, >= 20 obstacle, 10-19 ignored).
std::optional<TruthMap> truthMapFromString(const std::string& name);

}  // namespace pcl_greenseg
