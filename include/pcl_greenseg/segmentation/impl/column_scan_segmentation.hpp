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
    if (!in_indices_[i] || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      valid_[i] = kPixelUndefined;
    else if (i < width_ || !(p.z > -10.0F && p.z < 100.0F) || d_[i] < d_min)
      valid_[i] = kPixelInvalid;  // row 0 (7), heights out of range and the robot's own (2)
    else
      valid_[i] = kPixelValid;
  }
}

template <typename PointT>
void ColumnScanSegmentation<PointT>::computeInclines(std::size_t column) {
  using namespace column_scan;
  // The original measures against the first pixel with a height (an invalid one too: too
  // near, out of range) at least 5 rows up and below row 0; nearest such row per row.
  defined_at_or_above_.resize(static_cast<std::size_t>(height_));
  int nearest = -1;
  for (int row = 0; row < height_; ++row) {
    if (row > 0 && valid_[pixel(row, column)] != kPixelUndefined) nearest = row;
    defined_at_or_above_[row] = nearest;
  }
  for (int row = height_ - 1; row > kInclineRows; --row) {
    const std::size_t i = pixel(row, column);
    if (valid_[i] == kPixelUndefined) continue;
    const int far_row = defined_at_or_above_[row - kInclineRows];
    // Nothing above: the original compares with the base_link origin (h 0, d 0), which is
    // an overhang for every pixel farther than 5 cm.
    const float far_d = far_row < 0 ? 0.0F : d_[pixel(far_row, column)];
    const float far_h = far_row < 0 ? 0.0F : h_[pixel(far_row, column)];
    const float dd = far_d - d_[i], dh = far_h - h_[i];
    if (dd < -kOverhangDistance)
      incline_[i] = kInclineMarker;
    else if (std::abs(dh) < kFlatEpsilon)
      incline_[i] = 0.0F;
    else if (std::abs(dd) < kFlatEpsilon)
      incline_[i] = dh > 0.0F ? kInclineMarker : -kInclineMarker;  // a vertical face
    else
      incline_[i] = dh / std::abs(dd);
  }
}

template <typename PointT>
float ColumnScanSegmentation<PointT>::floorAt(float d, float last_height) const {
  // The height recorded at the largest distance not above d; where none is that near, the
  // height recorded last (the original's surfaceHeightMax; 0, the base_link floor, before
  // the column records any).
  auto it = std::upper_bound(
      floor_.begin(), floor_.end(), d,
      [](float value, const std::pair<float, float>& entry) { return value < entry.first; });
  return it == floor_.begin() ? last_height : std::prev(it)->second;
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
bool ColumnScanSegmentation<PointT>::fewSteepAbove(int row, std::size_t column,
                                                   float tan_incline) const {
  using namespace column_scan;
  // The next kOutlierSample pixels up the column that have a height and a non-zero incline
  // (rows 1-5 and flat pixels have none and are passed over), and how many of them are steep.
  const int allowed =
      static_cast<int>(std::ceil(static_cast<float>(kOutlierSample) * kOutlierRatio));
  int sampled = 0, steep = 0;
  for (int r = row - 1; r >= 1 && sampled < kOutlierSample; --r) {
    const std::size_t j = pixel(r, column);
    if (valid_[j] == kPixelUndefined) continue;
    const float incline = std::abs(incline_[j]);
    if (incline == 0.0F) continue;
    ++sampled;
    if (!(incline < tan_incline)) ++steep;
  }
  return steep < allowed;
}

template <typename PointT>
bool ColumnScanSegmentation<PointT>::jumpAhead(int row, std::size_t column, float reference,
                                               float look_ahead) const {
  using namespace column_scan;
  // Every pixel with a height further up, until one lies look_ahead beyond this pixel's
  // distance (that one is still tested, as in the original); nearer ones do not stop it.
  const float h_surface = static_cast<float>(parameters_.max_surface_height);
  const float d = d_[pixel(row, column)];
  float distance = 0.0F;
  for (int r = row - 1; r >= 1 && distance < look_ahead; --r) {
    const std::size_t j = pixel(r, column);
    if (valid_[j] == kPixelUndefined) continue;
    if (std::abs(h_[j] - reference) > h_surface) return true;
    distance = d_[j] - d;
  }
  return false;
}

template <typename PointT>
void ColumnScanSegmentation<PointT>::scanColumn(std::size_t column,
                                                std::vector<ColumnScanLabel>& labels,
                                                std::vector<float>& confidences) {
  using namespace column_scan;
  const auto h_surface = static_cast<float>(parameters_.max_surface_height);
  const auto robot_height = static_cast<float>(parameters_.robot_height);
  const auto tan_incline = static_cast<float>(std::tan(parameters_.max_incline * M_PI / 180.0));
  const float look_ahead = h_surface / tan_incline;

  floor_.clear();
  bool on_ground = true;
  bool cliff_checked = false;
  float last_height = 0.0F;  // the height recorded last (the original's surfaceHeightMax)

  // 7: row 0 is not scanned; it keeps "undefined" where it has no point, else "invalid".
  const std::size_t top = pixel(0, column);
  labels[top] =
      valid_[top] == kPixelUndefined ? ColumnScanLabel::kUndefined : ColumnScanLabel::kInvalid;
  confidences[top] = 0.0F;
  for (int row = height_ - 1; row >= 1; --row) {
    const std::size_t i = pixel(row, column);
    ColumnScanLabel& label = labels[i];
    float& confidence = confidences[i];
    confidence = 0.0F;
    if (valid_[i] == kPixelUndefined) {  // 1
      label = ColumnScanLabel::kUndefined;
      continue;
    }
    if (valid_[i] == kPixelInvalid) {  // 2
      label = ColumnScanLabel::kInvalid;
      continue;
    }
    const float h = h_[i], d = d_[i];
    const float above_floor = h - floorAt(d, last_height);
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
    if (!on_ground) {
      // Off the ground for good: how far from the floor. Exactly on it gives no evidence
      // either way and stays unknown (0).
      confidence = std::min(1.0F, std::abs(floorAt(d, last_height) - h) / h_surface);
      label = byConfidence(confidence, ColumnScanLabel::kUnknown);
      continue;
    }
    // On the ground, every band pixel becomes the floor here, a steep one too (before it is
    // judged): so a low outlier lowers the floor the next pixels are measured against.
    recordGround(d, h);
    last_height = h;
    const bool steep = !(std::abs(incline_[i]) < tan_incline);  // up or down
    if (steep || cliff) {
      if (fewSteepAbove(row, column, tan_incline)) {
        if (cliff) {  // a drop with nothing steep above it: the rest of the column is lost
          recordGround(d, kCliffFloor);
          last_height = kCliffFloor;
          on_ground = false;
        }  // else an outlier: still ground
      } else if (jumpAhead(row, column, h, look_ahead)) {
        on_ground = false;
      }
    }
    // The pixel that leaves the ground keeps its ground flag: against its own height its
    // confidence is 0 and it stays ground; after a cliff it is 1 (obstacle).
    confidence = std::min(1.0F, std::abs(last_height - h) / h_surface);
    label = byConfidence(confidence, ColumnScanLabel::kGround);
  }
}

}  // namespace pcl_greenseg
