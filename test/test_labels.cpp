#include <gtest/gtest.h>

#include <cstring>

#include "pcl_greenseg/common/labels.h"

using pcl_greenseg::decodeLabel;
using pcl_greenseg::encodeLabel;
using pcl_greenseg::Label;
using pcl_greenseg::LabelScheme;

TEST(Labels, ZeroIsNeverGround) {
  EXPECT_EQ(pcl_greenseg::labelFromValue(0), Label::kUnknown);
  EXPECT_EQ(pcl_greenseg::toValue(Label::kGround), 1U);
}

TEST(Labels, SchemesRoundTripTheirClasses) {
  for (Label l :
       {Label::kGround, Label::kObstacle, Label::kAbove, Label::kNoise, Label::kUnknown}) {
    EXPECT_EQ(decodeLabel(encodeLabel(l, LabelScheme::kGreenSeg), LabelScheme::kGreenSeg), l);
    EXPECT_EQ(decodeLabel(encodeLabel(l, LabelScheme::kReference), LabelScheme::kReference), l);
  }
  // GroundFloor has no noise class.
  for (Label l : {Label::kGround, Label::kObstacle, Label::kAbove})
    EXPECT_EQ(decodeLabel(encodeLabel(l, LabelScheme::kGroundFloor), LabelScheme::kGroundFloor), l);
}

TEST(Labels, PublishedNumberings) {
  EXPECT_EQ(encodeLabel(Label::kGround, LabelScheme::kReference), 0U);
  EXPECT_EQ(encodeLabel(Label::kNoise, LabelScheme::kReference), 3U);
  EXPECT_EQ(encodeLabel(Label::kUnknown, LabelScheme::kReference), 255U);
  EXPECT_EQ(encodeLabel(Label::kGround, LabelScheme::kGroundFloor), 3U);
  EXPECT_EQ(encodeLabel(Label::kObstacle, LabelScheme::kGroundFloor), 5U);
  EXPECT_EQ(encodeLabel(Label::kAbove, LabelScheme::kGroundFloor), 6U);
  EXPECT_EQ(decodeLabel(4, LabelScheme::kGroundFloor), Label::kObstacle);  // elevated
  EXPECT_EQ(decodeLabel(1, LabelScheme::kGroundFloor), Label::kUnknown);
}

TEST(Labels, SchemeNames) {
  EXPECT_EQ(pcl_greenseg::labelSchemeFromString("reference"), LabelScheme::kReference);
  EXPECT_FALSE(pcl_greenseg::labelSchemeFromString("bogus").has_value());
}

TEST(Labels, ColoursFollowThePaper) {
  const auto ground = pcl_greenseg::labelColor(Label::kGround);
  EXPECT_GT(ground.g, ground.r);
  EXPECT_GT(ground.g, ground.b);
  const auto above = pcl_greenseg::labelColor(Label::kAbove);
  EXPECT_EQ(above.g, above.b);
  float packed = pcl_greenseg::packedLabelColor(Label::kGround);
  std::uint32_t bits = 0;
  std::memcpy(&bits, &packed, sizeof(bits));
  EXPECT_EQ(bits, (0U << 16) | (200U << 8) | 0U);
}
