#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <pcl/PCLPointCloud2.h>
#include <Eigen/Geometry>

#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/evaluation/evaluation.h"

namespace pcl_greenseg {

/// Truth ground that a GreenSeg output labels obstacle or noise, by the first verification
/// test it fails, in the order LabelFuser applies them.
struct RejectedGround {
  std::uint64_t few_neighbours = 0;  ///< |N_i| < n_neighbors: noise (Sec. 3.2.1)
  std::uint64_t normal = 0;          ///< rho_i < rho_min (Eq. 14)
  std::uint64_t curvature = 0;       ///< kappa_i > kappa_max (Eq. 16)
  std::uint64_t not_reached = 0;     ///< passed both, not grown into from the seed (Eqs. 17-19)
  std::uint64_t total() const { return few_neighbours + normal + curvature + not_reached; }
};

/// The scores of the truth points whose depth lies in [near, far).
struct DepthBand {
  double near = 0.0;
  double far = std::numeric_limits<double>::infinity();
  ConfusionMatrix matrix;
  RejectedGround rejected;
};

/// Scores split by depth along the truth sensor's optical axis. A depth camera's noise
/// grows with z^2 and its samples of the floor thin out with distance, so where in depth a
/// method wins or loses ground explains a total that a single score hides.
///
/// The depth of a point is z of R^T (p - t), with (t, R) the truth cloud's VIEWPOINT: the
/// camera's own z for an optical-frame cloud (VIEWPOINT identity), the same for a base_link
/// cloud that records its camera pose. Points with non-finite coordinates have no depth and
/// count in no band (their labels still count in the tool's total).
class DepthBandEvaluation {
 public:
  /// `edges`: ascending band limits in metres, all > 0; the bands are [0, e_0), [e_0, e_1),
  /// ..., [e_last, inf). `thresholds` holds the n_neighbors, rho_min and kappa_max the
  /// prediction was made with (for RejectedGround).
  DepthBandEvaluation(const std::vector<double>& edges, const GreenSegParameters& thresholds);

  /// Checks `edges` for the constructor; false with a one-line error.
  static bool validEdges(const std::vector<double>& edges, std::string& error);

  /// Adds one frame. The rejection split needs the prediction's `neighbours`, `rho` and
  /// `kappa` fields (what pcl_greenseg writes); without them it stays off for every frame.
  /// Fails (nothing added) on a missing field or differing point counts.
  bool addFrame(const pcl::PCLPointCloud2& truth, const Eigen::Vector4f& truth_origin,
                const Eigen::Quaternionf& truth_orientation, const std::string& truth_field,
                const TruthMap& truth_map, const pcl::PCLPointCloud2& predicted,
                const std::string& predicted_field, LabelScheme predicted_scheme,
                std::string& error);

  const std::vector<DepthBand>& bands() const { return bands_; }
  /// True when every frame added carried the verification fields.
  bool hasRejections() const { return frames_ > 0 && frames_with_fields_ == frames_; }

  /// A Markdown table, one row per band: truth points of ground and obstacle, ground
  /// recall and IoU, obstacle recall and IoU, mean IoU, missed obstacles and, with
  /// hasRejections(), the share of the band's truth ground lost to each test.
  std::string format() const;

 private:
  std::size_t bandOf(double depth) const;

  std::vector<DepthBand> bands_;
  GreenSegParameters thresholds_;
  std::size_t frames_ = 0, frames_with_fields_ = 0;
};

}  // namespace pcl_greenseg
