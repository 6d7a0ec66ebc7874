#include "pcl_greenseg/evaluation/disagreement.h"

#include <cstdio>
#include <limits>
#include <sstream>

namespace pcl_greenseg {

void Disagreement::add(Label truth, Label first, Label second) {
  if (truth == Label::kUnknown || first == Label::kUnknown || second == Label::kUnknown) return;
  ++compared_;
  if (first == second) return;
  if (first == truth)
    ++first_right_;
  else if (second == truth)
    ++second_right_;
  else
    ++neither_right_;
  if (truth == Label::kObstacle) {
    if (first == Label::kGround) ++missed_by_first_only_;
    if (second == Label::kGround) ++missed_by_second_only_;
  }
}

Disagreement& Disagreement::operator+=(const Disagreement& other) {
  compared_ += other.compared_;
  first_right_ += other.first_right_;
  second_right_ += other.second_right_;
  neither_right_ += other.neither_right_;
  missed_by_first_only_ += other.missed_by_first_only_;
  missed_by_second_only_ += other.missed_by_second_only_;
  return *this;
}

double Disagreement::agreement() const {
  if (compared_ == 0) return std::numeric_limits<double>::quiet_NaN();
  return 1.0 - static_cast<double>(differing()) / static_cast<double>(compared_);
}

bool Disagreement::operator==(const Disagreement& other) const {
  return compared_ == other.compared_ && first_right_ == other.first_right_ &&
         second_right_ == other.second_right_ && neither_right_ == other.neither_right_ &&
         missed_by_first_only_ == other.missed_by_first_only_ &&
         missed_by_second_only_ == other.missed_by_second_only_;
}

bool compareLabellings(const std::vector<std::uint32_t>& truth,
                       const std::vector<std::uint32_t>& first,
                       const std::vector<std::uint32_t>& second, const TruthMap& truth_map,
                       LabelScheme scheme, Disagreement& result, std::string& error) {
  if (first.size() != truth.size() || second.size() != truth.size()) {
    error = "truth has " + std::to_string(truth.size()) + " points, the two labellings " +
            std::to_string(first.size()) + " and " + std::to_string(second.size());
    return false;
  }
  Disagreement frame;
  for (std::size_t i = 0; i < truth.size(); ++i)
    frame.add(truth_map(truth[i]).value_or(Label::kUnknown), decodeLabel(first[i], scheme),
              decodeLabel(second[i], scheme));
  result = frame;
  return true;
}

bool compareClouds(const pcl::PCLPointCloud2& truth, const std::string& truth_field,
                   const TruthMap& truth_map, const pcl::PCLPointCloud2& first,
                   const pcl::PCLPointCloud2& second, const std::string& field, LabelScheme scheme,
                   Disagreement& result, std::string& error) {
  std::vector<std::uint32_t> truth_labels, first_labels, second_labels;
  std::string why;
  if (!readLabelField(truth, truth_field, truth_labels, why)) {
    error = "truth cloud: " + why;
    return false;
  }
  if (!readLabelField(first, field, first_labels, why)) {
    error = "first cloud: " + why;
    return false;
  }
  if (!readLabelField(second, field, second_labels, why)) {
    error = "second cloud: " + why;
    return false;
  }
  return compareLabellings(truth_labels, first_labels, second_labels, truth_map, scheme, result,
                           error);
}

namespace {
std::string share(std::uint64_t part, std::uint64_t whole) {
  if (whole == 0) return "n/a";
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f %%",
                100.0 * static_cast<double>(part) / static_cast<double>(whole));
  return text;
}
}  // namespace

std::string formatDisagreement(const Disagreement& d, const std::string& first_name,
                               const std::string& second_name) {
  std::ostringstream out;
  char agreement[32];
  std::snprintf(agreement, sizeof(agreement), "%.4f %%", 100.0 * d.agreement());
  out << first_name << " vs " << second_name << ": " << d.differing() << " of " << d.compared()
      << " points in the truth labelled differently (agreement "
      << (d.compared() == 0 ? std::string("n/a") : std::string(agreement)) << ")\n";
  out << "where they differ, the truth sides with " << first_name << " at " << d.firstRight()
      << " (" << share(d.firstRight(), d.differing()) << "), with " << second_name << " at "
      << d.secondRight() << " (" << share(d.secondRight(), d.differing()) << "), with neither at "
      << d.neitherRight() << " (" << share(d.neitherRight(), d.differing()) << ")\n";
  out << "truth obstacles called ground by " << first_name << " alone: " << d.missedByFirstOnly()
      << ", by " << second_name << " alone: " << d.missedBySecondOnly() << '\n';
  return out.str();
}

}  // namespace pcl_greenseg
