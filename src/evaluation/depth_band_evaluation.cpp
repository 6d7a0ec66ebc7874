#include "pcl_greenseg/evaluation/depth_band_evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace pcl_greenseg {

namespace {

std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string percent(std::uint64_t part, std::uint64_t whole) {
  if (whole == 0) return "-";
  return fixed(100.0 * static_cast<double>(part) / static_cast<double>(whole), 1) + " %";
}

std::string bandName(const DepthBand& band) {
  if (!std::isfinite(band.far)) return fixed(band.near, 2) + " -";
  return fixed(band.near, 2) + " - " + fixed(band.far, 2);
}

}  // namespace

DepthBandEvaluation::DepthBandEvaluation(const std::vector<double>& edges,
                                         const GreenSegParameters& thresholds)
    : thresholds_(thresholds) {
  double near = 0.0;
  for (const double edge : edges) {
    DepthBand band;
    band.near = near;
    band.far = edge;
    bands_.push_back(band);
    near = edge;
  }
  DepthBand last;
  last.near = near;
  bands_.push_back(last);
}

bool DepthBandEvaluation::validEdges(const std::vector<double>& edges, std::string& error) {
  if (edges.empty()) {
    error = "no depth band edge";
    return false;
  }
  double previous = 0.0;
  for (const double edge : edges) {
    if (!std::isfinite(edge) || !(edge > previous)) {
      error = "depth band edges must be finite, > 0 and ascending";
      return false;
    }
    previous = edge;
  }
  return true;
}

std::size_t DepthBandEvaluation::bandOf(double depth) const {
  // The first band whose far limit lies beyond the depth; the last band has none.
  std::size_t k = 0;
  while (k + 1 < bands_.size() && depth >= bands_[k].far) ++k;
  return k;
}

bool DepthBandEvaluation::addFrame(const pcl::PCLPointCloud2& truth,
                                   const Eigen::Vector4f& truth_origin,
                                   const Eigen::Quaternionf& truth_orientation,
                                   const std::string& truth_field, const TruthMap& truth_map,
                                   const pcl::PCLPointCloud2& predicted,
                                   const std::string& predicted_field, LabelScheme predicted_scheme,
                                   std::string& error) {
  std::vector<std::uint32_t> truth_labels, predicted_labels;
  std::vector<double> x, y, z;
  std::string why;
  if (!readLabelField(truth, truth_field, truth_labels, why) ||
      !readScalarField(truth, "x", x, why) || !readScalarField(truth, "y", y, why) ||
      !readScalarField(truth, "z", z, why)) {
    error = "truth cloud: " + why;
    return false;
  }
  if (!readLabelField(predicted, predicted_field, predicted_labels, why)) {
    error = "predicted cloud: " + why;
    return false;
  }
  if (truth_labels.size() != predicted_labels.size()) {
    error = "truth has " + std::to_string(truth_labels.size()) + " points, prediction " +
            std::to_string(predicted_labels.size());
    return false;
  }
  // The verification fields are optional: a base-stage or column-scan output has none.
  std::vector<double> neighbours, rho, kappa;
  const bool has_fields = readScalarField(predicted, "neighbours", neighbours, why) &&
                          readScalarField(predicted, "rho", rho, why) &&
                          readScalarField(predicted, "kappa", kappa, why);

  const Eigen::Matrix3d to_camera = truth_orientation.cast<double>().toRotationMatrix().transpose();
  const Eigen::Vector3d origin = truth_origin.head<3>().cast<double>();
  for (std::size_t i = 0; i < truth_labels.size(); ++i) {
    const Eigen::Vector3d p(x[i], y[i], z[i]);
    if (!p.allFinite()) continue;
    const double depth = (to_camera * (p - origin)).z();
    DepthBand& band = bands_[bandOf(depth)];
    const Label t = truth_map(truth_labels[i]).value_or(Label::kUnknown);
    const Label predicted_label = decodeLabel(predicted_labels[i], predicted_scheme);
    band.matrix.add(t, predicted_label);
    if (!has_fields || t != Label::kGround ||
        (predicted_label != Label::kObstacle && predicted_label != Label::kNoise))
      continue;
    // LabelFuser's order: too few neighbours first, then Eqs. 14 and 16, then the region.
    if (!(neighbours[i] >= thresholds_.n_neighbors))
      ++band.rejected.few_neighbours;
    else if (!(rho[i] >= thresholds_.rho_min))
      ++band.rejected.normal;
    else if (!(kappa[i] <= thresholds_.kappa_max))
      ++band.rejected.curvature;
    else
      ++band.rejected.not_reached;
  }
  ++frames_;
  if (has_fields) ++frames_with_fields_;
  return true;
}

std::string DepthBandEvaluation::format() const {
  const bool rejections = hasRejections();
  std::string out =
      "| depth [m] | ground points | obstacle points | ground R | ground IoU | obstacle R | "
      "obstacle IoU | mean IoU | missed obstacles |";
  std::string rule = "|---|---|---|---|---|---|---|---|---|";
  if (rejections) {
    out += " ground lost: few neighbours | rho < rho_min | kappa > kappa_max | not reached |";
    rule += "---|---|---|---|";
  }
  out += "\n" + rule + "\n";
  for (const DepthBand& band : bands_) {
    const ClassMetrics ground = band.matrix.metrics(Label::kGround);
    const ClassMetrics obstacle = band.matrix.metrics(Label::kObstacle);
    out += "| " + bandName(band) + " | " + std::to_string(ground.support) + " | " +
           std::to_string(obstacle.support) + " | " + fixed(ground.recall, 3) + " | " +
           fixed(ground.iou, 3) + " | " + fixed(obstacle.recall, 3) + " | " +
           fixed(obstacle.iou, 3) + " | " + fixed(band.matrix.mean().iou, 3) + " | " +
           (obstacle.support == 0 ? std::string("-")
                                  : fixed(100.0 * band.matrix.missedObstacleRate(), 1) + " %") +
           " |";
    if (rejections) {
      const RejectedGround& r = band.rejected;
      out += " " + percent(r.few_neighbours, ground.support) + " | " +
             percent(r.normal, ground.support) + " | " + percent(r.curvature, ground.support) +
             " | " + percent(r.not_reached, ground.support) + " |";
    }
    out += "\n";
  }
  return out;
}

}  // namespace pcl_greenseg
