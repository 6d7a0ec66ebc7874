#pragma once

// The built scene the fast-path tests share (lattice, box): a floor seen from 1 m at 45
// degrees down with a tall and a low box, ray-cast (ray_cast_scene.h), and the pipeline run
// on it with one search method.

#include <vector>

#include <gtest/gtest.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"
#include "ray_cast_scene.h"

namespace pcl_greenseg::test::two_box {

using Cloud = pcl::PointCloud<pcl::PointXYZL>;

constexpr int kWidth = 320, kHeight = 240;
constexpr float kF = 280.0F, kCx = 159.5F, kCy = 119.5F;
inline const Eigen::Isometry3f kMount = fromXyzRpy(0.0, 0.0, 1.0, 0.0, 45.0, 0.0).cast<float>();

/// The floor with a box [1.0, 1.2] x [-0.1, 0.1] x [0, 0.3] and a second, low one
/// [1.3, 1.5] x [0.2, 0.4] x [0, 0.08], depth noise `noise_m`.
inline Cloud renderBoxes(float noise_m) {
  const std::vector<Box> boxes = {{{1.0F, -0.1F, 0.0F}, {1.2F, 0.1F, 0.3F}},
                                  {{1.3F, 0.2F, 0.0F}, {1.5F, 0.4F, 0.08F}}};
  return renderDepth(PinholeImage{kWidth, kHeight, kF, kCx, kCy}, kMount, boxes, {}, noise_m);
}

/// The bare floor, no noise.
inline Cloud renderFloor() {
  return renderDepth(PinholeImage{kWidth, kHeight, kF, kCx, kCy}, kMount, {});
}

/// `parameters` with the scene's mount.
inline GreenSegResult runPipeline(const Cloud& camera, const GreenSegParameters& parameters) {
  GreenSegPipeline pipeline(parameters);
  pipeline.setExtrinsics(kMount);
  GreenSegResult result;
  pipeline.compute(camera, result);
  return result;
}

/// Table 2 with `search`, the scene's mount.
inline GreenSegResult runPipeline(const Cloud& camera, SearchMethod search) {
  GreenSegParameters parameters;
  parameters.search = search;
  return runPipeline(camera, parameters);
}

/// Label agreement of a candidate with a reference over the valid points, and their
/// ground IoU; both must have the same valid points (a failed assertion otherwise).
struct Agreement {
  std::size_t valid = 0;
  double same = 0.0;        ///< share of valid points with the same label
  double ground_iou = 0.0;  ///< both ground / either ground
};
inline Agreement agreementOf(const GreenSegResult& candidate, const GreenSegResult& reference) {
  Agreement out;
  std::size_t same = 0, both = 0, either = 0;
  for (std::size_t i = 0; i < reference.cloud->size(); ++i) {
    const Label a = labelFromValue((*reference.cloud)[i].label);
    const Label b = labelFromValue((*candidate.cloud)[i].label);
    EXPECT_EQ(a == Label::kUnknown, b == Label::kUnknown) << i;  // the same valid points
    if (a == Label::kUnknown) continue;
    ++out.valid;
    same += a == b ? 1 : 0;
    both += (a == Label::kGround && b == Label::kGround) ? 1 : 0;
    either += (a == Label::kGround || b == Label::kGround) ? 1 : 0;
  }
  out.same = out.valid ? static_cast<double>(same) / out.valid : 0.0;
  out.ground_iou = either ? static_cast<double>(both) / either : 0.0;
  return out;
}

/// On the tall box (x 1.0-1.2, y -0.1-0.1) or the low one (x 1.3-1.5, y 0.2-0.4), walls
/// included: ray-cast points lie on the faces to float precision.
inline bool onTallBox(const pcl::PointXYZL& p) {
  return p.x > 0.998F && p.x < 1.202F && p.y > -0.102F && p.y < 0.102F && p.z > 0.01F;
}
inline bool onLowBox(const pcl::PointXYZL& p) {
  return p.x > 1.298F && p.x < 1.502F && p.y > 0.198F && p.y < 0.402F && p.z > 0.01F;
}

/// A fast path against the exact organized path on the scene, without and with 2 mm of
/// depth noise: the same image, and label agreement and ground IoU of at least `bar`.
inline void expectAgreementWithExact(SearchMethod search, double bar) {
  for (const float noise : {0.0F, 0.002F}) {
    const Cloud camera = renderBoxes(noise);
    const GreenSegResult exact = runPipeline(camera, SearchMethod::kOrganized);
    const GreenSegResult fast = runPipeline(camera, search);
    ASSERT_EQ(fast.search, toString(search));
    ASSERT_EQ(exact.search, "organized");
    ASSERT_EQ(fast.cloud->size(), exact.cloud->size());
    EXPECT_EQ(fast.cloud->width, static_cast<std::uint32_t>(kWidth));
    EXPECT_EQ(fast.cloud->height, static_cast<std::uint32_t>(kHeight));
    const Agreement agreement = agreementOf(fast, exact);
    ASSERT_GT(agreement.valid, 40000U);
    EXPECT_GE(agreement.same, bar) << "noise " << noise;
    EXPECT_GE(agreement.ground_iou, bar) << "noise " << noise;
  }
}

}  // namespace pcl_greenseg::test::two_box
