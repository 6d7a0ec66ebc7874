#include "pcl_greenseg/segmentation/greenseg_result.h"

#include <nlohmann/json.hpp>

#include <array>
#include <iomanip>
#include <limits>
#include <sstream>

namespace pcl_greenseg {

pcl::PointCloud<pcl::PointXYZL> GreenSegResult::obstacleCloud() const {
  pcl::PointCloud<pcl::PointXYZL> obstacles;
  obstacles.header = cloud->header;
  obstacles.sensor_origin_ = cloud->sensor_origin_;
  obstacles.sensor_orientation_ = cloud->sensor_orientation_;
  obstacles.reserve(obstacle_indices.size());
  for (const auto i : obstacle_indices) obstacles.push_back((*cloud)[i]);
  obstacles.width = static_cast<std::uint32_t>(obstacles.size());
  obstacles.height = 1;
  obstacles.is_dense = true;
  return obstacles;
}

pcl::PointCloud<PointGreenSeg> GreenSegResult::toGreenSegCloud(LabelScheme scheme) const {
  pcl::PointCloud<PointGreenSeg> out;
  out.header = cloud->header;
  out.sensor_origin_ = cloud->sensor_origin_;
  out.sensor_orientation_ = cloud->sensor_orientation_;
  out.resize(cloud->size());
  out.width = cloud->width;
  out.height = cloud->height;
  out.is_dense = cloud->is_dense;
  const bool has_surface = normals->size() == cloud->size();
  const bool has_rho = rho.size() == cloud->size();
  const bool has_counts = neighbours.size() == cloud->size();
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  // Looked up, not switched on: labels change from point to point, and labelColor's branches
  // were 4 % of the samples of a decimated learn-frame stream (perf).
  std::array<float, kNumLabels> colours{};
  std::array<std::uint32_t, kNumLabels> codes{};
  for (std::size_t l = 0; l < kNumLabels; ++l) {
    colours[l] = packedLabelColor(static_cast<Label>(l));
    codes[l] = encodeLabel(static_cast<Label>(l), scheme);
  }
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const auto& in = (*cloud)[i];
    auto& o = out[i];
    o.x = in.x;
    o.y = in.y;
    o.z = in.z;
    const auto label = static_cast<std::size_t>(labelFromValue(in.label));
    o.rgb = colours[label];
    o.label = codes[label];
    const pcl::Normal* m = has_surface ? &(*normals)[i] : nullptr;
    o.normal_x = m ? m->normal_x : kNaN;
    o.normal_y = m ? m->normal_y : kNaN;
    o.normal_z = m ? m->normal_z : kNaN;
    o.kappa = m ? m->curvature : kNaN;
    o.rho = has_rho ? rho[i] : kNaN;
    o.neighbours = has_counts ? neighbours[i] : 0;
  }
  return out;
}

std::string GreenSegResult::summary() const {
  std::ostringstream line;
  line << std::fixed << std::setprecision(3);
  line << cloud->size() << " points, " << valid_points << " valid:";
  for (Label label :
       {Label::kGround, Label::kObstacle, Label::kAbove, Label::kNoise, Label::kUnknown})
    line << ' ' << toString(label) << ' ' << label_counts[toValue(label)];
  if (method == "column_scan") {
    line << " | column scan (no plane)";
  } else if (plane_found) {
    line << " | plane " << plane.normal.x() << ' ' << plane.normal.y() << ' ' << plane.normal.z()
         << ' ' << plane.d << " (theta " << std::setprecision(2) << plane.inclineDegrees()
         << " deg)";
  } else {
    line << " | no plane within max_incline: nothing is ground";
  }
  if (!search.empty()) line << " | " << search << " search";
  line << std::setprecision(1) << " | ms:";
  for (const auto& timing : timings) line << ' ' << timing.stage << ' ' << timing.ms;
  line << " total " << total_ms;
  return line.str();
}

std::string GreenSegResult::summaryJson() const {
  nlohmann::ordered_json json;
  json["method"] = method;
  json["points"] = cloud->size();
  json["valid_points"] = valid_points;
  nlohmann::ordered_json labels;
  for (Label label :
       {Label::kGround, Label::kObstacle, Label::kAbove, Label::kNoise, Label::kUnknown})
    labels[toString(label)] = label_counts[toValue(label)];
  json["labels"] = labels;
  nlohmann::ordered_json plane_json;
  plane_json["found"] = plane_found;
  if (plane_found) {
    plane_json["coefficients"] = {plane.normal.x(), plane.normal.y(), plane.normal.z(), plane.d};
    plane_json["incline_deg"] = plane.inclineDegrees();
  }
  json["plane"] = plane_json;
  json["stages"] = {{"base_ground", base_ground_points},
                    {"rho_candidates", rho_candidates},
                    {"kappa_candidates", kappa_candidates},
                    {"region", region_points},
                    {"obstacles", obstacle_indices.size()}};
  json["seed"] = seed;
  json["search"] = search;
  if (!search_note.empty()) json["search_note"] = search_note;
  json["exact_points"] = exact_points;
  nlohmann::ordered_json timings_json;
  for (const auto& timing : timings) timings_json[timing.stage] = timing.ms;
  timings_json["total"] = total_ms;
  json["timings_ms"] = timings_json;
  return json.dump();
}

}  // namespace pcl_greenseg
