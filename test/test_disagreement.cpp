// Disagreement: two labellings scored against the truth where they differ, on hand-built
// labels whose every count is worked out below.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "pcl_greenseg/evaluation/disagreement.h"

using pcl_greenseg::Disagreement;
using pcl_greenseg::LabelScheme;

namespace {

constexpr std::uint32_t U = 0, G = 1, O = 2, A = 3, N = 4;  // greenseg numbering

// Point by point: 0 agree; 1 second right; 2 first right, an obstacle only the second calls
// ground; 3 second right, an obstacle only the first calls ground; 4 both call an obstacle
// ground (no disagreement); 5 first right; 6 neither right; 7 not in the truth; 8 not
// labelled by the first; 9 agree.
const std::vector<std::uint32_t> kTruth = {G, G, O, O, O, A, N, U, G, O};
const std::vector<std::uint32_t> kFirst = {G, O, O, G, G, A, O, G, U, O};
const std::vector<std::uint32_t> kSecond = {G, G, G, O, G, O, A, O, G, O};

Disagreement compare(const std::vector<std::uint32_t>& truth,
                     const std::vector<std::uint32_t>& first,
                     const std::vector<std::uint32_t>& second,
                     const std::string& map = "greenseg") {
  Disagreement d;
  std::string error;
  EXPECT_TRUE(pcl_greenseg::compareLabellings(truth, first, second,
                                              *pcl_greenseg::truthMapFromString(map),
                                              LabelScheme::kGreenSeg, d, error))
      << error;
  return d;
}

}  // namespace

TEST(Disagreement, CountsWhoseLabelTheTruthIsWhereTheTwoDiffer) {
  const Disagreement d = compare(kTruth, kFirst, kSecond);
  EXPECT_EQ(d.compared(), 8U);
  EXPECT_EQ(d.differing(), 5U);
  EXPECT_EQ(d.firstRight(), 2U);
  EXPECT_EQ(d.secondRight(), 2U);
  EXPECT_EQ(d.neitherRight(), 1U);
  EXPECT_EQ(d.missedByFirstOnly(), 1U);
  EXPECT_EQ(d.missedBySecondOnly(), 1U);
  EXPECT_DOUBLE_EQ(d.agreement(), 3.0 / 8.0);
}

TEST(Disagreement, SwappingTheLabellingsSwapsTheirCounts) {
  const Disagreement d = compare(kTruth, kFirst, kSecond);
  const Disagreement swapped = compare(kTruth, kSecond, kFirst);
  EXPECT_EQ(swapped.compared(), d.compared());
  EXPECT_EQ(swapped.firstRight(), d.secondRight());
  EXPECT_EQ(swapped.secondRight(), d.firstRight());
  EXPECT_EQ(swapped.neitherRight(), d.neitherRight());
  // Point 2 against point 3: drop point 3 and only the second misses an obstacle alone.
  std::vector<std::uint32_t> first = kFirst;
  first[3] = O;
  const Disagreement fewer = compare(kTruth, first, kSecond);
  EXPECT_EQ(fewer.missedByFirstOnly(), 0U);
  EXPECT_EQ(fewer.missedBySecondOnly(), 1U);
  EXPECT_EQ(compare(kTruth, kSecond, first).missedByFirstOnly(), 1U);
}

TEST(Disagreement, FramesAddUpAndALabellingAgainstItselfNeverDiffers) {
  Disagreement total = compare(kTruth, kFirst, kSecond);
  total += compare(kTruth, kFirst, kFirst);
  EXPECT_EQ(total.compared(), 8U + 8U);
  EXPECT_EQ(total.differing(), 5U);
  EXPECT_DOUBLE_EQ(total.agreement(), 11.0 / 16.0);
  EXPECT_EQ(compare(kTruth, kFirst, kFirst).differing(), 0U);
}

TEST(Disagreement, TheTruthMapDecidesWhatCounts) {
  // mOSD: 0 ignored, 1-9 the table (ground), 10-19 ignored, >= 20 objects.
  const Disagreement d = compare({0, 1, 15, 20, 31}, {G, G, O, O, G}, {O, O, G, G, O}, "mosd");
  EXPECT_EQ(d.compared(), 3U);
  EXPECT_EQ(d.firstRight(), 2U);   // the table, the first object
  EXPECT_EQ(d.secondRight(), 1U);  // the second object, which the first calls ground
  EXPECT_EQ(d.missedByFirstOnly(), 1U);
  EXPECT_EQ(d.missedBySecondOnly(), 1U);
}

TEST(Disagreement, NothingComparedHasNoAgreementAndSizesMustMatch) {
  EXPECT_TRUE(std::isnan(compare({U, U}, {G, O}, {O, G}).agreement()));
  EXPECT_TRUE(std::isnan(Disagreement().agreement()));
  Disagreement d = compare(kTruth, kFirst, kSecond);
  const Disagreement before = d;
  std::string error;
  EXPECT_FALSE(pcl_greenseg::compareLabellings(kTruth, kFirst, {G},
                                               *pcl_greenseg::truthMapFromString("greenseg"),
                                               LabelScheme::kGreenSeg, d, error));
  EXPECT_NE(error.find("10 points"), std::string::npos) << error;
  EXPECT_EQ(d, before);
}

TEST(Disagreement, TheReportNamesBothAndTheirShares) {
  const std::string text =
      pcl_greenseg::formatDisagreement(compare(kTruth, kFirst, kSecond), "fast", "exact");
  EXPECT_NE(text.find("fast vs exact: 5 of 8 points"), std::string::npos) << text;
  EXPECT_NE(text.find("agreement 37.5000 %"), std::string::npos) << text;
  EXPECT_NE(
      text.find("with fast at 2 (40.0 %), with exact at 2 (40.0 %), with neither at 1 (20.0 %)"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("by fast alone: 1, by exact alone: 1"), std::string::npos) << text;
}
