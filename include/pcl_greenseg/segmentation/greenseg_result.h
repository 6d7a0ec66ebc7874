#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/common/point_types.h"
#include "pcl_greenseg/segmentation/ground_plane.h"

namespace pcl_greenseg {

struct StageTiming {
  std::string stage;
  double ms = 0.0;
};

/// Everything one frame through GreenSegPipeline produces. Per-point arrays are aligned
/// with `cloud` (same size, same order; organized input stays organized).
struct GreenSegResult {
  /// The labelled cloud in base_link (Eq. 8 / the fused labels); invalid points label 0.
  pcl::PointCloud<pcl::PointXYZL>::Ptr cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZL>>();
  /// Local normal m_i and kappa_i (`curvature`) of base ground points; NaN elsewhere.
  pcl::PointCloud<pcl::Normal>::Ptr normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
  std::vector<float> rho;                 ///< rho_i (Eq. 13); NaN where not computed
  std::vector<std::uint32_t> neighbours;  ///< |N_i| (Eq. 10); 0 where not computed
  pcl::Indices obstacle_indices;          ///< P_obs (Eq. 8 base) or P_obs^RG (Eq. 21)

  std::string method;  ///< toString(Method) of what labelled the frame
  bool plane_found = false;
  GroundPlane plane;
  pcl::index_t seed = -1;  ///< p_s of Eq. 17, -1 without region growing

  std::size_t valid_points = 0;        ///< |P_valid| after Eqs. 1-2
  std::size_t base_ground_points = 0;  ///< |P_ground^(0)|
  std::size_t rho_candidates = 0;      ///< |P_ground^rho|  (Eq. 14)
  std::size_t kappa_candidates = 0;    ///< |P_ground^kappa| (Eq. 16)
  std::size_t region_points = 0;       ///< |P_ground^RG|   (Eq. 19)
  /// Where the neighbourhoods came from: "organized" (image grid) or "kdtree" (reference),
  /// and under search = auto why the kd-tree was taken ("" otherwise).
  std::string search;
  std::string search_note;
  std::size_t exact_points = 0;  ///< organized path: points decided by its exact pass
  std::array<std::size_t, kNumLabels> label_counts{};

  std::vector<StageTiming> timings;
  double total_ms = 0.0;

  /// P_obs^RG as its own cloud (points copied, unorganized).
  pcl::PointCloud<pcl::PointXYZL> obstacleCloud() const;

  /// The cloud with colours, rho, kappa, normals and |N_i|, labels in `scheme`.
  pcl::PointCloud<PointGreenSeg> toGreenSegCloud(LabelScheme scheme = LabelScheme::kGreenSeg) const;

  /// One line: points per label, the plane, ms per stage.
  std::string summary() const;

  /// The same as one JSON object: {"points", "valid_points", "labels": {name: count},
  /// "plane": {"found", "coefficients": [nx, ny, nz, d], "incline_deg"}, "stages": counts
  /// per verification step, "seed", "timings_ms": {stage: ms, ..., "total"}}.
  std::string summaryJson() const;
};

}  // namespace pcl_greenseg
