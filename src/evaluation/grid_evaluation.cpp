#include "pcl_greenseg/evaluation/grid_evaluation.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace pcl_greenseg {

bool GridEvaluation::add(const OccupancyGrid& predicted, const OccupancyGrid& truth, double robot_x,
                         double robot_y, std::string& error) {
  if (predicted.width != truth.width || predicted.height != truth.height ||
      predicted.resolution != truth.resolution || predicted.origin_x != truth.origin_x ||
      predicted.origin_y != truth.origin_y || predicted.size() != truth.size()) {
    error = "the predicted and truth grids differ in geometry";
    return false;
  }
  for (std::uint32_t row = 0; row < truth.height; ++row) {
    const double dy = truth.cellCentreY(row) - robot_y;
    for (std::uint32_t col = 0; col < truth.width; ++col) {
      const bool truth_occupied = truth.at(col, row) == kCellOccupied;
      const std::int8_t guess = predicted.at(col, row);
      predicted_occupied_ += guess == kCellOccupied;
      if (!truth_occupied) continue;
      ++truth_occupied_;
      both_occupied_ += guess == kCellOccupied;
      const double dx = truth.cellCentreX(col) - robot_x;
      const double distance = std::sqrt(dx * dx + dy * dy);
      for (std::size_t k = 0; k < kRanges.size(); ++k) {
        if (!(distance <= kRanges[k])) continue;
        ++occupied_within_[k];
        called_free_[k] += guess == kCellFree;
      }
    }
  }
  ++frames_;
  return true;
}

double GridEvaluation::occupiedRecall() const {
  return truth_occupied_ == 0 ? std::numeric_limits<double>::quiet_NaN()
                              : static_cast<double>(both_occupied_) / truth_occupied_;
}

double GridEvaluation::occupiedPrecision() const {
  return predicted_occupied_ == 0 ? std::numeric_limits<double>::quiet_NaN()
                                  : static_cast<double>(both_occupied_) / predicted_occupied_;
}

std::string GridEvaluation::summary() const {
  char line[256];
  std::snprintf(line, sizeof(line),
                "occupied recall %.4f precision %.4f; obstacle cells called free within "
                "1/2/3 m: %llu/%llu/%llu of %llu/%llu/%llu truth occupied (%llu frames)",
                occupiedRecall(), occupiedPrecision(),
                static_cast<unsigned long long>(called_free_[0]),
                static_cast<unsigned long long>(called_free_[1]),
                static_cast<unsigned long long>(called_free_[2]),
                static_cast<unsigned long long>(occupied_within_[0]),
                static_cast<unsigned long long>(occupied_within_[1]),
                static_cast<unsigned long long>(occupied_within_[2]),
                static_cast<unsigned long long>(frames_));
  return line;
}

}  // namespace pcl_greenseg
