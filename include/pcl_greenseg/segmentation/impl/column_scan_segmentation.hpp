#pragma once

#include <algorithm>
#include <cmath>

#include <pcl/console/print.h>

#include "pcl_greenseg/segmentation/column_scan_segmentation.h"

namespace pcl_greenseg {

namespace column_scan {
// Pixel states of preparePixels(): cascade steps 1, 2 and 7, decided before the scan.
constexpr std::uint8_t kPixelUndefined = 0;
constexpr std::uint8_t kPixelInvalid = 1;
constexpr std::uint8_t kPixelValid = 2;

// The final label from a confidence (the original's last pass): > 0.9 obstacle, > 0
// elevated, otherwise what the cascade said.
inline ColumnScanLabel byConfidence(float confidence, ColumnScanLabel otherwise) {
  if (confidence > 0.9F) return ColumnScanLabel::kObstacle;
  if (confidence > 0.0F) return ColumnScanLabel::kElevated;
  return otherwise;
}
}  // namespace column_scan

template <typename PointT>
bool ColumnScanSegmentation<PointT>::segment(std::vector<ColumnScanLabel>& labels,
                                             std::vector<float>& confidences) {
  labels.clear();
  confidences.clear();
  incline_.clear();
  const std::string problem = validate(parameters_);
  if (!problem.empty()) {
    PCL_ERROR("[pcl_greenseg::ColumnScanSegmentation] %s\n", problem.c_str());
    return false;
  }
  if (!input_) {
    PCL_ERROR("[pcl_greenseg::ColumnScanSegmentation] no input cloud\n");
    return false;
  }
  if (input_->height < 2 || input_->width * input_->height != input_->size()) {
    PCL_ERROR("[pcl_greenseg::ColumnScanSegmentation] the cloud is not organized (%u x %u)\n",
              input_->width, input_->height);
    return false;
  }
  if (!this->initCompute()) return false;
  width_ = input_->width;
  height_ = static_cast<int>(input_->height);
  labels.resize(input_->size());
  confidences.resize(input_->size());
  preparePixels();
  for (std::size_t column = 0; column < width_; ++column) {
    computeInclines(column);
    scanColumn(column, labels, confidences);
  }
  this->deinitCompute();
  return true;
}

template <typename PointT>
void ColumnScanSegmentation<PointT>::preparePixels() {
  using namespace column_scan;
  const std::size_t n = input_->size();
  h_.resize(n), d_.resize(n), valid_.resize(n);
  incline_.assign(n, 0.0F);
  // initCompute() fills indices_ with every point when none were set.
  in_indices_.assign(n, 0);
  for (const auto index : *indices_)
    if (index >= 0 && static_cast<std::size_t>(index) < n) in_indices_[index] = 1;
  const auto d_min = static_cast<float>(parameters_.min_distance_to_ego);
  for (std::size_t i = 0; i < n; ++i) {
    const PointT& p = (*input_)[i];
    h_[i] = p.z;
    d_[i] = std::sqrt(p.x * p.x + p.y * p.y);
    if (i < width_) {
      valid_[i] = kPixelInvalid;  // row 0 is always invalid, even where it is NaN
    } else if (!in_indices_[i] || !std::isfinite(p.x) || !std::isfinite(p.y) ||
               !std::isfinite(p.z)) {
      valid_[i] = kPixelUndefined;
    } else if (!(p.z > -10.0F && p.z < 100.0F) || d_[i] < d_min) {
      valid_[i] = kPixelInvalid;
    } else {
      valid_[i] = kPixelValid;
    }
  }
}

template <typename PointT>
void ColumnScanSegmentation<PointT>::computeInclines(std::size_t column) {
  using namespace column_scan;
  // Nearest valid row at or above each row, so "the first valid pixel at least 5 rows
  // higher" is one look-up. Row 0 is invalid, so no incline is measured against it.
  valid_at_or_above_.resize(static_cast<std::size_t>(height_));
  int nearest = -1;
  for (int row = 0; row < height_; ++row) {
    if (valid_[pixel(row, column)] == kPixelValid) nearest = row;
    valid_at_or_above_[row] = nearest;
  }
  for (int row = height_ - 1; row >= kInclineRows; --row) {
    const std::size_t i = pixel(row, column);
    if (valid_[i] != kPixelValid) continue;
    const int far_row = valid_at_or_above_[row - kInclineRows];
    if (far_row < 0) continue;  // nothing valid above: no evidence of an incline (0)
    const std::size_t j = pixel(far_row, column);
    const float dd = d_[j] - d_[i], dh = h_[j] - h_[i];
    if (dd < -kOverhangDistance) {
      incline_[i] = kInclineMarker;
    } else if (dd == 0.0F) {
      // A vertical face: as steep as an overhang upwards, as flat as a drop downwards.
      incline_[i] = dh > 0.0F ? kInclineMarker : (dh < 0.0F ? -kInclineMarker : 0.0F);
    } else {
      incline_[i] = dh / std::abs(dd);
    }
  }
}

template <typename PointT>
float ColumnScanSegmentation<PointT>::floorAt(float d) const {
  // Largest recorded distance not above d; before any, the base_link floor z = 0 (the
  // robot stands on it, so it is the floor until the column shows another).
  auto it = std::upper_bound(
      floor_.begin(), floor_.end(), d,
      [](float value, const std::pair<float, float>& entry) { return value < entry.first; });
  return it == floor_.begin() ? 0.0F : std::prev(it)->second;
}

template <typename PointT>
void ColumnScanSegmentation<PointT>::recordGround(float d, float h) {
  // Same answers as the original's std::map (a later height overwrites the same distance);
  // ground mostly arrives with growing d, so this is nearly always an append.
  auto it = std::lower_bound(
      floor_.begin(), floor_.end(), d,
      [](const std::pair<float, float>& entry, float value) { return entry.first < value; });
  if (it != floor_.end() && it->first == d)
    it->second = h;
  else
    floor_.insert(it, {d, h});
}

template <typename PointT>
void ColumnScanSegmentation<PointT>::scanColumn(std::size_t column,
                                                std::vector<ColumnScanLabel>& labels,
                                                std::vector<float>& confidences) {
  using namespace column_scan;
  const auto h_surface = static_cast<float>(parameters_.max_surface_height);
  const auto robot_height = static_cast<float>(parameters_.robot_height);
  const auto tan_incline = static_cast<float>(std::tan(parameters_.max_incline * M_PI / 180.0));
  // The look-ahead is measured along the column in horizontal distance from the pixel: every
  // valid pixel further up not farther than d + this, stopping at the first one beyond.
  const float look_ahead = h_surface / tan_incline;
  const float min_steep = static_cast<float>(kOutlierSample) * kOutlierRatio;

  floor_.clear();
  bool on_ground = true;
  bool cliff_checked = false;
  float last_ground = 0.0F;  // as floorAt(): the base_link floor until ground is recorded

  for (int row = height_ - 1; row >= 0; --row) {
    const std::size_t i = pixel(row, column);
    ColumnScanLabel& label = labels[i];
    float& confidence = confidences[i];
    confidence = 0.0F;
    if (valid_[i] == kPixelUndefined) {  // 1
      label = ColumnScanLabel::kUndefined;
      continue;
    }
    if (valid_[i] == kPixelInvalid) {  // 2 and 7
      label = ColumnScanLabel::kInvalid;
      continue;
    }
    const float h = h_[i], d = d_[i];
    const float floor = floorAt(d);
    const float above_floor = h - floor;
    if (above_floor > kCeiling) {  // 3; confidence 0 keeps it "above" in the final pass
      label = ColumnScanLabel::kAbove;
      continue;
    }
    if (above_floor > robot_height) {  // 4: 1 at robot_height falling to 0 at the ceiling
      confidence = (kCeiling - above_floor) / (kCeiling - robot_height);
      label = byConfidence(confidence, ColumnScanLabel::kAbove);
      continue;
    }
    if (above_floor > h_surface) {  // 5
      confidence = 1.0F;
      label = ColumnScanLabel::kObstacle;
      on_ground = false;
      continue;
    }
    // 6: inside the surface band.
    bool cliff = false;
    if (!cliff_checked) {  // only the first pixel that reaches the band
      cliff_checked = true;
      cliff = h < -tan_incline * d;  // slope from the base_link origin below -tan(max_incline)
    }
    const bool steep = !(incline_[i] < tan_incline);
    if (on_ground && !steep && !cliff) {
      label = ColumnScanLabel::kGround;
      recordGround(d, h);
      last_ground = h;
      continue;
    }
    if (on_ground) {
      // "Also steep": a sample pixel fails the test that this one failed (the incline, or
      // the origin slope of the cliff check).
      int steep_count = 0, sampled = 0;
      for (int r = row - 1; r >= 0 && sampled < kOutlierSample; --r) {
        const int up = valid_at_or_above_[r];
        if (up < 0) break;
        r = up;
        const std::size_t j = pixel(r, column);
        ++sampled;
        if ((steep && !(incline_[j] < tan_incline)) || (cliff && h_[j] < -tan_incline * d_[j]))
          ++steep_count;
      }
      bool leaves = false;
      if (static_cast<float>(steep_count) >= min_steep) {
        for (int r = row - 1; r >= 0; --r) {
          const int up = valid_at_or_above_[r];
          if (up < 0) break;
          r = up;
          const std::size_t j = pixel(r, column);
          if (d_[j] > d + look_ahead) break;
          if (std::abs(h_[j] - last_ground) > h_surface) {
            leaves = true;
            break;
          }
        }
      }
      if (!leaves) {
        // An outlier, or a steep patch that stays in the band: ground, but its height is
        // not trusted as the floor.
        label = ColumnScanLabel::kGround;
        continue;
      }
      on_ground = false;
    }
    // Off the ground for good: how far from the floor. Exactly on it gives no evidence
    // either way and stays unknown (0).
    confidence = std::min(1.0F, std::abs(floor - h) / h_surface);
    label = byConfidence(confidence, ColumnScanLabel::kUnknown);
  }
}

}  // namespace pcl_greenseg
