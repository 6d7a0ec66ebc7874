#include "pcl_greenseg/common/labels.h"

#include <cstring>

namespace pcl_greenseg {

namespace {
constexpr std::uint32_t kReferenceInvalid = 255;
}  // namespace

std::uint32_t encodeLabel(Label label, LabelScheme scheme) {
  switch (scheme) {
    case LabelScheme::kGreenSeg:
      return toValue(label);
    case LabelScheme::kReference:
      switch (label) {
        case Label::kGround:
          return 0;
        case Label::kObstacle:
          return 1;
        case Label::kAbove:
          return 2;
        case Label::kNoise:
          return 3;
        case Label::kUnknown:
          return kReferenceInvalid;
      }
      break;
    case LabelScheme::kGroundFloor:
      switch (label) {
        case Label::kUnknown:
          return 1;
        case Label::kNoise:
          return 2;
        case Label::kGround:
          return 3;
        case Label::kObstacle:
          return 5;
        case Label::kAbove:
          return 6;
      }
      break;
  }
  return toValue(Label::kUnknown);
}

Label decodeLabel(std::uint32_t value, LabelScheme scheme) {
  switch (scheme) {
    case LabelScheme::kGreenSeg:
      return labelFromValue(value);
    case LabelScheme::kReference:
      switch (value) {
        case 0:
          return Label::kGround;
        case 1:
          return Label::kObstacle;
        case 2:
          return Label::kAbove;
        case 3:
          return Label::kNoise;
        default:
          return Label::kUnknown;
      }
    case LabelScheme::kGroundFloor:
      switch (value) {
        case 3:
          return Label::kGround;
        case 4:
        case 5:
          return Label::kObstacle;
        case 6:
          return Label::kAbove;
        default:
          return Label::kUnknown;
      }
  }
  return Label::kUnknown;
}

std::optional<LabelScheme> labelSchemeFromString(const std::string& name) {
  if (name == "greenseg") return LabelScheme::kGreenSeg;
  if (name == "reference") return LabelScheme::kReference;
  if (name == "groundfloor") return LabelScheme::kGroundFloor;
  return std::nullopt;
}

std::string toString(LabelScheme scheme) {
  switch (scheme) {
    case LabelScheme::kGreenSeg:
      return "greenseg";
    case LabelScheme::kReference:
      return "reference";
    case LabelScheme::kGroundFloor:
      return "groundfloor";
  }
  return "greenseg";
}

std::string toString(Label label) {
  switch (label) {
    case Label::kUnknown:
      return "unknown";
    case Label::kGround:
      return "ground";
    case Label::kObstacle:
      return "obstacle";
    case Label::kAbove:
      return "above";
    case Label::kNoise:
      return "noise";
  }
  return "unknown";
}

LabelColor labelColor(Label label) {
  switch (label) {
    case Label::kGround:
      return {0, 200, 0};
    case Label::kObstacle:
      return {160, 32, 240};
    case Label::kAbove:
      return {0, 230, 230};
    case Label::kNoise:
      return {255, 140, 0};
    case Label::kUnknown:
      return {90, 90, 90};
  }
  return {90, 90, 90};
}

float packedLabelColor(Label label) {
  const LabelColor c = labelColor(label);
  const std::uint32_t packed =
      (static_cast<std::uint32_t>(c.r) << 16) | (static_cast<std::uint32_t>(c.g) << 8) | c.b;
  float rgb = 0.0F;
  std::memcpy(&rgb, &packed, sizeof(rgb));
  return rgb;
}

}  // namespace pcl_greenseg
