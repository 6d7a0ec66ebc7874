#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <pcl/PCLPointCloud2.h>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/evaluation/evaluation.h"

namespace pcl_greenseg {

/// Two labellings of the same frames, scored against the truth only where they differ.
/// Their agreement says how often a fast path and its reference differ, not which of them
/// is right: where the reference is not the truth (an exact path that carries the paper's
/// own errors), a low agreement can be the fast path being right more often. Counts add
/// up over frames (micro-average), as confusion matrices do.
class Disagreement {
 public:
  /// One point: its truth (kUnknown: not in D_GT, left out), then the first and the second
  /// labelling's labels. A point either labelling leaves kUnknown is left out too: it was
  /// not processed (Eq. 2), so there is nothing to compare.
  void add(Label truth, Label first, Label second);
  Disagreement& operator+=(const Disagreement& other);

  /// Points in D_GT that both labellings label.
  std::uint64_t compared() const { return compared_; }
  /// Of those, the points labelled differently.
  std::uint64_t differing() const { return first_right_ + second_right_ + neither_right_; }
  /// Differing points whose truth is the first labelling's label.
  std::uint64_t firstRight() const { return first_right_; }
  /// Differing points whose truth is the second labelling's label.
  std::uint64_t secondRight() const { return second_right_; }
  /// Differing points whose truth is neither label.
  std::uint64_t neitherRight() const { return neither_right_; }
  /// Truth obstacles the first labelling calls ground and the second does not: obstacles
  /// only the first misses (missedObstacleRate's error).
  std::uint64_t missedByFirstOnly() const { return missed_by_first_only_; }
  std::uint64_t missedBySecondOnly() const { return missed_by_second_only_; }
  /// 1 - differing / compared; NaN when nothing was compared.
  double agreement() const;

  bool operator==(const Disagreement& other) const;
  bool operator!=(const Disagreement& other) const { return !(*this == other); }

 private:
  std::uint64_t compared_ = 0;
  std::uint64_t first_right_ = 0, second_right_ = 0, neither_right_ = 0;
  std::uint64_t missed_by_first_only_ = 0, missed_by_second_only_ = 0;
};

/// One frame: truth values through `truth_map`, both labellings decoded from `scheme`.
/// Fails (result untouched) when the three sizes are not the same.
bool compareLabellings(const std::vector<std::uint32_t>& truth,
                       const std::vector<std::uint32_t>& first,
                       const std::vector<std::uint32_t>& second, const TruthMap& truth_map,
                       LabelScheme scheme, Disagreement& result, std::string& error);

/// readLabelField on the three clouds, then compareLabellings. Errors say which cloud failed.
bool compareClouds(const pcl::PCLPointCloud2& truth, const std::string& truth_field,
                   const TruthMap& truth_map, const pcl::PCLPointCloud2& first,
                   const pcl::PCLPointCloud2& second, const std::string& field, LabelScheme scheme,
                   Disagreement& result, std::string& error);

/// The report's lines: how many points differ, which labelling the truth sides with where
/// they do (counts and shares), and the obstacles each one alone calls ground.
std::string formatDisagreement(const Disagreement& d, const std::string& first_name,
                               const std::string& second_name);

}  // namespace pcl_greenseg
