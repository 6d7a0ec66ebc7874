#include "pcl_greenseg/segmentation/impl/column_scan_segmentation.hpp"

#include <sstream>

#include <pcl/point_types.h>

namespace pcl_greenseg {

namespace {

std::string describe(const char* name, double value, const char* requirement) {
  std::ostringstream line;
  line << "parameter " << name << " = " << value << " must be " << requirement;
  return line.str();
}

}  // namespace

Label toLabel(ColumnScanLabel label) {
  switch (label) {
    case ColumnScanLabel::kGround:
      return Label::kGround;
    case ColumnScanLabel::kElevated:  // as the paper's comparison maps it (labels.h)
    case ColumnScanLabel::kObstacle:
      return Label::kObstacle;
    case ColumnScanLabel::kAbove:
      return Label::kAbove;
    case ColumnScanLabel::kUnknown:
    case ColumnScanLabel::kUndefined:
    case ColumnScanLabel::kInvalid:
      break;
  }
  return Label::kUnknown;
}

ColumnScanParameters ColumnScanParameters::fromTable2(const GreenSegParameters& parameters) {
  ColumnScanParameters p = shipped();
  p.max_surface_height = parameters.max_surface_height;
  p.max_incline = parameters.max_incline;
  p.robot_height = parameters.robot_height;
  return p;
}

ColumnScanParameters ColumnScanParameters::shipped() {
  ColumnScanParameters p;
  p.max_surface_height = 0.05;
  p.min_distance_to_ego = 0.4;
  p.max_incline = 15.0;
  p.robot_height = 2.0;
  return p;
}

std::string validate(const ColumnScanParameters& p) {
  if (!(std::isfinite(p.max_surface_height) && p.max_surface_height > 0.0))
    return describe("max_surface_height", p.max_surface_height, "> 0");
  if (!(std::isfinite(p.min_distance_to_ego) && p.min_distance_to_ego >= 0.0))
    return describe("min_distance_to_ego", p.min_distance_to_ego, ">= 0");
  // 0 would make the look-ahead distance max_surface_height / tan(max_incline) infinite.
  if (!(std::isfinite(p.max_incline) && p.max_incline > 0.0 && p.max_incline < 90.0))
    return describe("max_incline", p.max_incline, "in (0, 90) degrees");
  if (!(std::isfinite(p.robot_height) && p.robot_height > p.max_surface_height))
    return describe("robot_height", p.robot_height, "> max_surface_height");
  // Step 4's confidence falls from robot_height to the fixed ceiling.
  if (!(p.robot_height < static_cast<double>(column_scan::kCeiling)))
    return describe("robot_height", p.robot_height, "< 3 m (the fixed ceiling)");
  return "";
}

template class ColumnScanSegmentation<pcl::PointXYZL>;
template class ColumnScanSegmentation<pcl::PointXYZRGBL>;

}  // namespace pcl_greenseg
