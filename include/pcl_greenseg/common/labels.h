#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace pcl_greenseg {

/// Per-point classes written into the `label` field of every output cloud.
/// Zero is deliberately *not* ground: a default-constructed point (label 0) must
/// never be mistaken for drivable terrain.
enum class Label : std::uint32_t {
  kUnknown = 0,   ///< invalid / not processed: NaN, outside the range filters (Eq. 2)
  kGround = 1,    ///< drivable ground (verified by region growing in the full pipeline)
  kObstacle = 2,  ///< h_ground < z <= H_robot, or rejected ground (Eq. 21)
  kAbove = 3,     ///< z > H_robot: overhanging structure
  kNoise = 4,     ///< below the ground, too few neighbours, or isotropic scatter
};

constexpr std::uint32_t kNumLabels = 5;

constexpr std::uint32_t toValue(Label label) { return static_cast<std::uint32_t>(label); }

/// Interoperable label numberings, selectable with `-label_scheme`.
enum class LabelScheme {
  kGreenSeg,     ///< this project: 0 unknown, 1 ground, 2 obstacle, 3 above, 4 noise
  kReference,    ///< the authors' Python ros2_greenseg: 0 ground, 1 obstacle, 2 above, 3 noise, 255
                 ///< invalid
  kGroundFloor,  ///< Intel's pointcloud_groundfloor_segmentation: 1 undefined, 2 invalid, 3 ground,
                 ///< 4 elevated, 5 obstacle, 6 above
};

/// Value of `label` in the given scheme. GroundFloor has no noise class: noise goes to its
/// "invalid" (2), unknown to its "undefined" (1).
std::uint32_t encodeLabel(Label label, LabelScheme scheme);

/// Inverse of encodeLabel. Values a scheme does not define decode to kUnknown;
/// GroundFloor's "elevated" (4) decodes to obstacle, as the paper's comparison maps it.
Label decodeLabel(std::uint32_t value, LabelScheme scheme);

/// "greenseg", "reference", "groundfloor".
std::optional<LabelScheme> labelSchemeFromString(const std::string& name);
std::string toString(LabelScheme scheme);

/// "unknown", "ground", "obstacle", "above", "noise".
std::string toString(Label label);

/// Label from a raw greenseg-scheme value; out-of-range values are kUnknown. Inline: the
/// pipeline calls it once per point of every frame.
inline Label labelFromValue(std::uint32_t value) {
  return value < kNumLabels ? static_cast<Label>(value) : Label::kUnknown;
}

struct LabelColor {
  std::uint8_t r, g, b;
};

/// Viewing colours as in the paper's figures: ground green, obstacle purple, above cyan;
/// noise orange, unknown dark grey.
LabelColor labelColor(Label label);

/// The colour packed the way PCL's `rgb` float field expects it.
float packedLabelColor(Label label);

}  // namespace pcl_greenseg
