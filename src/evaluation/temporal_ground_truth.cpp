#include "pcl_greenseg/evaluation/temporal_ground_truth.h"

#include <limits>

#include <pcl/point_types.h>

namespace pcl_greenseg {

std::optional<PsiDenominator> psiDenominatorFromString(const std::string& name) {
  if (name == "window") return PsiDenominator::kWindow;
  if (name == "observed") return PsiDenominator::kObserved;
  return std::nullopt;
}

std::string toString(PsiDenominator denominator) {
  return denominator == PsiDenominator::kWindow ? "window" : "observed";
}

std::optional<WindowEdges> windowEdgesFromString(const std::string& name) {
  if (name == "shift") return WindowEdges::kShift;
  if (name == "clip") return WindowEdges::kClip;
  return std::nullopt;
}

std::string toString(WindowEdges edges) { return edges == WindowEdges::kShift ? "shift" : "clip"; }

double TruthCoverage::coverage() const {
  return labelled == 0 ? std::numeric_limits<double>::quiet_NaN()
                       : static_cast<double>(defined) / static_cast<double>(labelled);
}

template class TemporalGroundTruth<pcl::PointXYZL>;
template class TemporalGroundTruth<pcl::PointXYZRGBL>;

}  // namespace pcl_greenseg
