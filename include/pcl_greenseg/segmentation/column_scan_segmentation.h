#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <pcl/pcl_base.h>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/common/parameters.h"

namespace pcl_greenseg {

/// Native labels of the original (uint32 label of PointXYZL).
enum class ColumnScanLabel : std::uint32_t {
  kUnknown = 0,
  kUndefined = 1,
  kInvalid = 2,
  kGround = 3,
  kElevated = 4,
  kObstacle = 5,
  kAbove = 6
};

/// ground -> Label::kGround, obstacle and elevated -> Label::kObstacle, above -> Label::kAbove,
/// unknown/undefined/invalid -> Label::kUnknown (labels.h).
Label toLabel(ColumnScanLabel label);

struct ColumnScanParameters {
  double max_surface_height = 0.12;  ///< [m] Table 2 h_ground
  double min_distance_to_ego = 0.4;  ///< [m] horizontal; not in Table 2: the shipped YAML's
  double max_incline = 30.0;         ///< [deg]
  double robot_height = 0.5;         ///< [m]
  /// The paper's run of the baseline: its parameter file with the three keys Table 2 gives
  /// taken from GreenSegParameters (max_surface_height, max_incline, robot_height);
  /// min_distance_to_ego, which Table 2 does not name, stays the file's 0.4 m.
  static ColumnScanParameters fromTable2(const GreenSegParameters& parameters);
  /// The package's shipped YAML: 0.05 m, 0.4 m, 15 deg, 2.0 m.
  static ColumnScanParameters shipped();
};

/// "" when valid, else one line naming the parameter.
std::string validate(const ColumnScanParameters& parameters);

/// The original's fixed constants (not parameters there either).
namespace column_scan {
constexpr float kCeiling = 3.0F;            ///< [m] above the floor: "above" with no doubt
constexpr int kInclineRows = 5;             ///< incline against the first pixel >= 5 rows up
constexpr float kOverhangDistance = 0.05F;  ///< [m] farther pixel this much closer: overhang
constexpr float kInclineMarker = 1000.0F;   ///< incline given to an overhang
constexpr int kOutlierSample = 10;          ///< valid pixels sampled above a steep pixel
constexpr float kOutlierRatio = 0.25F;      ///< fewer steep ones than this share: an outlier
constexpr float kFlatEpsilon = 1e-4F;       ///< [m] |dh| below it: flat; |dd| below it: vertical
constexpr float kCliffFloor = 100.0F;       ///< [m] floor recorded at a cliff: all beyond is off
}  // namespace column_scan

/// The baseline the paper's tables were measured against: Intel's
/// pointcloud_groundfloor_segmentation (Monitor.cpp of its public source; docs/baseline.md
/// lists every behaviour). No plane: every image column is scanned from the bottom row
/// upwards, following the floor's height profile (h = z, d = sqrt(x^2 + y^2) in base_link)
/// until something leaves the surface band. Invalid pixels (too near, heights out of range)
/// are labelled invalid but still take part in the inclines and look-aheads, as there.
template <typename PointT>
class ColumnScanSegmentation : public pcl::PCLBase<PointT> {
 public:
  using Ptr = pcl::shared_ptr<ColumnScanSegmentation<PointT>>;
  using ConstPtr = pcl::shared_ptr<const ColumnScanSegmentation<PointT>>;

  ColumnScanSegmentation() = default;

  void setParameters(const ColumnScanParameters& parameters) { parameters_ = parameters; }
  const ColumnScanParameters& getParameters() const { return parameters_; }

  /// Input: an organized cloud in base_link (x forward, y left, z up; image row 0 at the top).
  /// Points not in the indices (when indices are set) are treated as NaN (undefined).
  /// Fills one native label and one confidence per point (row-major, size = cloud size).
  /// Returns false (outputs cleared, PCL_ERROR) when the cloud is not organized (height < 2),
  /// and likewise without input or with invalid parameters.
  bool segment(std::vector<ColumnScanLabel>& labels, std::vector<float>& confidences);

  /// The incline of every pixel in the last segment(): dh / |dd| against the first pixel
  /// with a point >= kInclineRows up (below row 0; the base_link origin when there is none),
  /// kInclineMarker for an overhang, 0 for rows 0-5 and undefined pixels. The scan uses its
  /// absolute value: a drop is as steep as a rise. Row-major, size = cloud size.
  const std::vector<float>& getInclines() const { return incline_; }

 protected:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;
  using pcl::PCLBase<PointT>::use_indices_;

 private:
  /// Per-pixel h, d, validity and the incline against the pixel >= kInclineRows up.
  void preparePixels();
  void computeInclines(std::size_t column);
  void scanColumn(std::size_t column, std::vector<ColumnScanLabel>& labels,
                  std::vector<float>& confidences);
  /// Ground height at the largest recorded distance <= d (`last_height` if none).
  float floorAt(float d, float last_height) const;
  void recordGround(float d, float h);
  /// Fewer than kOutlierRatio of the next kOutlierSample inclined pixels above are steep.
  bool fewSteepAbove(int row, std::size_t column, float tan_incline) const;
  /// A pixel up the column within look_ahead of this one's distance leaves the band around
  /// `reference`.
  bool jumpAhead(int row, std::size_t column, float reference, float look_ahead) const;
  std::size_t pixel(int row, std::size_t column) const {
    return static_cast<std::size_t>(row) * width_ + column;
  }

  ColumnScanParameters parameters_;
  std::size_t width_ = 0;
  int height_ = 0;
  // Frame and column scratch, kept between frames: no allocation in the steady state.
  std::vector<float> h_, d_, incline_;
  std::vector<std::uint8_t> valid_, in_indices_;
  std::vector<int> defined_at_or_above_;  ///< per row of the column: nearest row <= it with a point
  std::vector<std::pair<float, float>> floor_;  ///< distance -> ground height, sorted by distance
};

}  // namespace pcl_greenseg
