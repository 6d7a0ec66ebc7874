#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <pcl/PCLPointCloud2.h>

#include "pcl_greenseg/common/labels.h"

namespace pcl_greenseg {

/// The set K of the paper's Sec. "Evaluation metrics", in reporting order.
constexpr std::array<Label, 4> kEvaluatedClasses = {Label::kGround, Label::kObstacle, Label::kAbove,
                                                    Label::kNoise};

/// Per-class scores of Eqs. 22-25. Values are NaN where the denominator is zero.
struct ClassMetrics {
  std::uint64_t tp = 0, fp = 0, fn = 0;
  std::uint64_t support = 0;  ///< truth points of this class
  double precision = 0.0;     ///< Eq. 22
  double recall = 0.0;        ///< Eq. 23
  double f1 = 0.0;            ///< Eq. 24
  double iou = 0.0;           ///< Eq. 25
};

/// The two-class reading of a confusion matrix: drivable ground against everything else
/// (obstacle, above and noise merged into "non-ground"), which is what a planner consumes.
/// Confusing obstacle with noise costs nothing here; calling an obstacle ground does. A
/// truth point predicted kUnknown is a false negative of its binary class, as in metrics().
struct GroundBinaryMetrics {
  ClassMetrics ground;
  ClassMetrics non_ground;
  double mean_iou = 0.0;  ///< over the two classes that have support (NaN with none)
  double accuracy = 0.0;  ///< points in their binary class / points in D_GT
};

/// Counts (truth, predicted) pairs over the five label values; micro-averaging over frames
/// is adding matrices. Truth kUnknown means "not in D_GT": those points stay in row 0 so a
/// report can say how many were left out, but they never enter total() or any score.
class ConfusionMatrix {
 public:
  void add(Label truth, Label predicted, std::uint64_t count = 1);
  ConfusionMatrix& operator+=(const ConfusionMatrix& other);
  std::uint64_t count(Label truth, Label predicted) const;
  /// Points in D_GT (truth not kUnknown).
  std::uint64_t total() const;
  /// Points whose truth is kUnknown.
  std::uint64_t ignored() const;

  /// Scores of one of the four classes (ground, obstacle, above, noise). A truth point
  /// predicted kUnknown is a false negative of its class. Throws std::invalid_argument
  /// for kUnknown, which is not a class of K.
  ClassMetrics metrics(Label k) const;

  /// Means over the classes that have truth support (classes absent from the truth have
  /// undefined recall and are left out, so a two-class dataset averages two classes).
  /// A supported class that is never predicted has undefined precision; it enters the
  /// mean precision as 0 so that ignoring a class cannot raise the score. tp/fp/fn/support
  /// are sums over the averaged classes. All scores are NaN when no class has support.
  ClassMetrics mean() const;

  /// The classes mean() averages, in kEvaluatedClasses order.
  std::vector<Label> supportedClasses() const;

  /// Ground vs non-ground (see GroundBinaryMetrics).
  GroundBinaryMetrics groundBinary() const;

  /// Share of truth obstacle points predicted ground: the costly error for a robot.
  /// NaN without obstacle truth.
  double missedObstacleRate() const;

  bool operator==(const ConfusionMatrix& other) const { return counts_ == other.counts_; }
  bool operator!=(const ConfusionMatrix& other) const { return !(*this == other); }

 private:
  std::array<std::array<std::uint64_t, kNumLabels>, kNumLabels> counts_{};
};

/// Maps a dataset's raw truth values onto the four classes; nullopt = ignore the point.
using TruthMap = std::function<std::optional<Label>(std::uint32_t)>;

/// Presets: "greenseg", "reference", "groundfloor" (decode the scheme; unknown ignored) and
/// "mosd" (0 ignored, 1-9 ground = the support plane, >= 20 obstacle, 10-19 ignored).
std::optional<TruthMap> truthMapFromString(const std::string& name);

/// Reads the scalar field `name` (COUNT 1, any integer or float type) of every point as a
/// label value, in point order (row-major for organized clouds). Fails with a one-line
/// `error` when the field is missing, not scalar, outside the point, the data is shorter
/// than width x height points, or a value is no label (negative, NaN, fractional, > 2^32-1)
/// rather than silently wrapping it into some other class.
bool readLabelField(const pcl::PCLPointCloud2& cloud, const std::string& name,
                    std::vector<std::uint32_t>& labels, std::string& error);

/// The same checks as readLabelField, for any scalar field read as a number (NaN and Inf
/// pass through as they are): x y z, or the rho / kappa / neighbours of a GreenSeg output.
bool readScalarField(const pcl::PCLPointCloud2& cloud, const std::string& name,
                     std::vector<double>& values, std::string& error);

/// Confusion matrix of one frame: truth values go through `truth_map`, predicted values are
/// decoded from `predicted_scheme`. Fails (matrix untouched) when the sizes differ.
bool evaluateLabels(const std::vector<std::uint32_t>& truth,
                    const std::vector<std::uint32_t>& predicted, const TruthMap& truth_map,
                    LabelScheme predicted_scheme, ConfusionMatrix& matrix, std::string& error);

/// readLabelField on both clouds, then evaluateLabels. Errors say which cloud failed.
bool evaluateClouds(const pcl::PCLPointCloud2& truth, const std::string& truth_field,
                    const TruthMap& truth_map, const pcl::PCLPointCloud2& predicted,
                    const std::string& predicted_field, LabelScheme predicted_scheme,
                    ConfusionMatrix& matrix, std::string& error);

}  // namespace pcl_greenseg
