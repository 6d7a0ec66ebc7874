#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <stdexcept>

#include "pcl_greenseg/segmentation/greenseg_pipeline.h"
#include "synthetic_scenes.h"

namespace pcl_greenseg::test {
namespace {

constexpr float kStep = 0.012F;

// Parameters for clouds built directly in base_link without a camera: distances are
// measured from the base_link origin.
GreenSegParameters sceneParameters() {
  GreenSegParameters p;
  p.min_distance_filtered = 0.0;
  p.max_distance_filtered = 10.0;
  p.radial_min_distance = 0.3;
  return p;
}

struct Scene {
  Cloud cloud;
  std::size_t floor_end, box_end, beam_end, patch_end, scatter_end, ghost_end, deep_ghost_end;
  Scene() {
    addFloor(cloud, 0.5F, 2.0F, -0.5F, 0.5F, kStep);
    floor_end = cloud.size();
    addBox(cloud, 1.0F, 1.2F, -0.1F, 0.1F, 0.3F, kStep);
    box_end = cloud.size();
    addFloor(cloud, 0.8F, 1.6F, 0.0F, 0.2F, kStep, 0.9F);  // a beam over the robot's height
    beam_end = cloud.size();
    addFloor(cloud, 2.3F, 2.5F, -0.1F, 0.1F, kStep, 0.1F);  // flat patch 10 cm up, cut off
    patch_end = cloud.size();
    addScatter(cloud, 40, 2.8F, 3.2F, -0.4F, 0.4F, -0.05F, 0.05F);  // sparse scatter at floor level
    scatter_end = cloud.size();
    addFloor(cloud, 1.4F, 1.6F, 0.2F, 0.4F, kStep, -0.10F);  // dense ghost patch under the floor
    ghost_end = cloud.size();
    addScatter(cloud, 200, 0.6F, 1.9F, -0.4F, 0.4F, -0.6F, -0.3F, 99U);  // deep multipath ghosts
    deep_ghost_end = cloud.size();
    cloud.push_back(nanPoint());
    cloud.push_back(point(0.1F, 0.0F, 0.0F));  // inside d_min
    finishUnorganized(cloud);
  }
};

float distanceToBox(const pcl::PointXYZL& p) {
  const float dx = std::max({1.0F - p.x, 0.0F, p.x - 1.2F});
  const float dy = std::max({-0.1F - p.y, 0.0F, p.y - 0.1F});
  return std::sqrt(dx * dx + dy * dy);
}

TEST(GreenSegPipeline, SceneGetsTheExpectedLabels) {
  const Scene scene;
  GreenSegPipeline pipeline(sceneParameters());
  GreenSegResult result;
  pipeline.compute(scene.cloud, result);
  const Cloud& out = *result.cloud;
  ASSERT_EQ(out.size(), scene.cloud.size());
  ASSERT_TRUE(result.plane_found);
  EXPECT_NEAR(result.plane.normal.z(), 1.0F, 1e-3);

  std::size_t floor_ground = 0, floor_far = 0;
  for (std::size_t i = 0; i < scene.floor_end; ++i) {
    const Label label = labelFromValue(out[i].label);
    ASSERT_NE(label, Label::kUnknown);
    // Beyond r of the box, the floor is plain floor, except its corners, where the
    // quarter disc holds fewer than n_neighbors points.
    if (distanceToBox(out[i]) > 0.06F) {
      ++floor_far;
      const Label expected = result.neighbours[i] >= 30 ? Label::kGround : Label::kNoise;
      ASSERT_EQ(label, expected) << "floor point " << out[i] << " |N| " << result.neighbours[i];
    }
    floor_ground += label == Label::kGround;
  }
  EXPECT_GT(floor_far, 9000U);
  for (std::size_t i = scene.floor_end; i < scene.box_end; ++i) {
    // Box walls are vertical: their rows inside the h_ground band fail rho and are promoted
    // (Eq. 21); only the rows at the floor's own level may join it.
    if (out[i].z > 0.035F) {
      ASSERT_NE(out[i].label, toValue(Label::kGround)) << "box point " << out[i];
    }
    if (out[i].z > 0.13F) {
      ASSERT_EQ(out[i].label, toValue(Label::kObstacle));
    }
  }
  for (std::size_t i = scene.box_end; i < scene.beam_end; ++i)
    ASSERT_EQ(out[i].label, toValue(Label::kAbove));
  for (std::size_t i = scene.beam_end; i < scene.patch_end; ++i) {  // flat but disconnected
    const Label expected = result.neighbours[i] >= 30 ? Label::kObstacle : Label::kNoise;
    ASSERT_EQ(out[i].label, toValue(expected)) << "patch point " << out[i];
  }
  for (std::size_t i = scene.patch_end; i < scene.scatter_end; ++i)  // |N_i| < n_neighbors
    ASSERT_EQ(out[i].label, toValue(Label::kNoise));
  for (std::size_t i = scene.scatter_end; i < scene.deep_ghost_end; ++i)
    ASSERT_NE(out[i].label, toValue(Label::kGround)) << "ghost point " << out[i];
  for (std::size_t i = scene.ghost_end; i < scene.deep_ghost_end; ++i)
    ASSERT_EQ(out[i].label, toValue(Label::kNoise));
  EXPECT_EQ(out[scene.deep_ghost_end].label, toValue(Label::kUnknown));      // NaN
  EXPECT_EQ(out[scene.deep_ghost_end + 1].label, toValue(Label::kUnknown));  // inside d_min

  // Bookkeeping agrees with the labels.
  EXPECT_EQ(result.label_counts[toValue(Label::kGround)], floor_ground);
  EXPECT_EQ(result.region_points, floor_ground);
  EXPECT_EQ(result.valid_points, scene.cloud.size() - 2);
  for (const auto i : result.obstacle_indices) {
    const Label label = labelFromValue(out[i].label);
    ASSERT_TRUE(label == Label::kObstacle || label == Label::kNoise);
  }
  ASSERT_GE(result.seed, 0);
  EXPECT_NEAR(out[result.seed].x, 0.5F, 1e-6);
}

TEST(GreenSegPipeline, BaseMethodSkipsVerification) {
  const Scene scene;
  GreenSegPipeline pipeline(sceneParameters(), Method::kBase);
  GreenSegResult result;
  pipeline.compute(scene.cloud, result);
  const Cloud& out = *result.cloud;
  for (std::size_t i = scene.beam_end; i < scene.patch_end; ++i)  // the floating patch fools Base
    ASSERT_EQ(out[i].label, toValue(Label::kGround));
  for (std::size_t i = scene.patch_end; i < scene.scatter_end; ++i)
    ASSERT_EQ(out[i].label, toValue(Label::kGround));
  EXPECT_EQ(result.region_points, 0U);
  EXPECT_TRUE(std::isnan(result.rho[0]));
  for (const auto i : result.obstacle_indices) {
    ASSERT_EQ(out[i].label, toValue(Label::kObstacle));
  }
}

TEST(GreenSegPipeline, DeterministicBitForBit) {
  Scene scene;
  GreenSegPipeline pipeline(sceneParameters());
  GreenSegResult first, second;
  pipeline.compute(scene.cloud, first);
  pipeline.compute(scene.cloud, second);
  ASSERT_EQ(first.cloud->size(), second.cloud->size());
  for (std::size_t i = 0; i < first.cloud->size(); ++i) {
    ASSERT_EQ((*first.cloud)[i].label, (*second.cloud)[i].label);
    ASSERT_EQ(std::memcmp(&first.rho[i], &second.rho[i], sizeof(float)), 0);
  }
  EXPECT_EQ(first.obstacle_indices, second.obstacle_indices);
}

TEST(GreenSegPipeline, OrganizedInputKeepsShapeAndEveryPointHasOneLabel) {
  Cloud cloud;
  addFloor(cloud, 0.5F, 1.5F, -0.4F, 0.4F, kStep);
  cloud.width = static_cast<std::uint32_t>(std::lround(1.0F / kStep)) + 1;
  cloud.height = static_cast<std::uint32_t>(cloud.size() / cloud.width);
  ASSERT_EQ(static_cast<std::size_t>(cloud.width) * cloud.height, cloud.size());
  for (std::size_t i = 0; i < cloud.size(); i += 7) cloud[i] = nanPoint();  // holes
  cloud.is_dense = false;
  GreenSegPipeline pipeline(sceneParameters());
  GreenSegResult result;
  pipeline.compute(cloud, result);
  EXPECT_EQ(result.cloud->width, cloud.width);
  EXPECT_EQ(result.cloud->height, cloud.height);
  EXPECT_EQ(result.normals->size(), cloud.size());
  std::size_t total = 0;
  for (const auto count : result.label_counts) total += count;
  EXPECT_EQ(total, cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    ASSERT_LT((*result.cloud)[i].label, kNumLabels);
    if (i % 7 == 0) {
      ASSERT_EQ((*result.cloud)[i].label, toValue(Label::kUnknown));
    }
  }
  EXPECT_GT(result.label_counts[toValue(Label::kGround)], cloud.size() / 2);
}

TEST(GreenSegPipeline, ExtrinsicsBringOpticalFrameIntoBaseLink) {
  // Camera 0.5 m up, pitched 30 degrees down, looking along +x: build the floor in base_link,
  // move it into the optical frame, and expect the pipeline to undo that.
  Eigen::Isometry3f camera_to_base = Eigen::Isometry3f::Identity();
  const Eigen::Matrix3f optical_to_body =
      (Eigen::Matrix3f() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();
  camera_to_base.linear() =
      Eigen::AngleAxisf(30.0F * static_cast<float>(M_PI) / 180.0F, Eigen::Vector3f::UnitY())
          .toRotationMatrix() *
      optical_to_body;
  camera_to_base.translation() = Eigen::Vector3f(0.0F, 0.0F, 0.5F);
  Cloud base;
  addFloor(base, 0.6F, 1.6F, -0.4F, 0.4F, kStep);
  pcl::PointCloud<pcl::PointXYZ> optical;
  for (const auto& p : base) {
    pcl::PointXYZ q;
    q.getVector3fMap() = camera_to_base.inverse() * p.getVector3fMap();
    optical.push_back(q);
  }
  GreenSegPipeline pipeline;  // Table 2 defaults: camera depth in [0.3, 3] m
  pipeline.setExtrinsics(camera_to_base);
  GreenSegResult result;
  pipeline.compute(optical, result);
  ASSERT_TRUE(result.plane_found);
  EXPECT_NEAR(result.plane.normal.z(), 1.0F, 1e-4);
  EXPECT_NEAR(result.plane.d, 0.0F, 1e-4);
  EXPECT_NEAR((*result.cloud)[0].z, 0.0F, 1e-5);
  EXPECT_GT(result.label_counts[toValue(Label::kGround)], base.size() * 9 / 10);
  EXPECT_NEAR(result.cloud->sensor_origin_.z(), 0.5F, 1e-6);
}

TEST(GreenSegPipeline, WithoutAPoseTheLimitsHoldFromTheOriginWhateverTheLastFrameHad) {
  // In base_link: 1.1 m and 3.5 m from the origin; Table 2 keeps [0.3, 3] m.
  Cloud cloud;
  pcl::PointXYZL near, far;
  near.x = 1.0F, near.y = 0.5F, near.z = 0.0F;
  far.x = 3.5F, far.y = 0.0F, far.z = 0.0F;
  cloud.push_back(near);
  cloud.push_back(far);
  GreenSegPipeline fresh;
  GreenSegResult result;
  fresh.compute(cloud, result);
  EXPECT_EQ(result.valid_points, 1U);
  // A frame from a camera 3 m out along x, then one without a pose: the same as fresh.
  GreenSegPipeline pipeline;
  Eigen::Isometry3f out_there = Eigen::Isometry3f::Identity();
  out_there.translation() = Eigen::Vector3f(3.0F, 0.0F, 0.0F);
  pipeline.setExtrinsics(out_there);
  pipeline.compute(cloud, result);
  pipeline.clearExtrinsics();
  pipeline.compute(cloud, result);
  EXPECT_EQ(result.valid_points, 1U);
}

TEST(GreenSegPipeline, HardButWellFormedClouds) {
  GreenSegPipeline pipeline(sceneParameters());
  GreenSegResult result;
  Cloud empty;
  pipeline.compute(empty, result);
  EXPECT_EQ(result.cloud->size(), 0U);
  EXPECT_FALSE(result.plane_found);

  Cloud nans;
  for (int k = 0; k < 100; ++k) nans.push_back(nanPoint());
  nans.width = 10;
  nans.height = 10;
  pipeline.compute(nans, result);
  EXPECT_EQ(result.label_counts[0], 100U);
  EXPECT_EQ(result.cloud->width, 10U);
  EXPECT_FALSE(result.plane_found);

  Cloud single;
  single.push_back(point(1.0F, 0.0F, 0.0F));
  pipeline.compute(single, result);
  EXPECT_FALSE(result.plane_found);
  EXPECT_NE((*result.cloud)[0].label, toValue(Label::kGround));

  Cloud identical;
  for (int k = 0; k < 500; ++k) identical.push_back(point(1.0F, 0.0F, 0.0F));
  finishUnorganized(identical);
  pipeline.compute(identical, result);
  EXPECT_FALSE(result.plane_found);
  for (const auto& p : *result.cloud) {
    ASSERT_NE(p.label, toValue(Label::kGround));
  }

  // Width x height that disagrees with the point count: treated as unorganized.
  Cloud lying;
  addFloor(lying, 0.5F, 1.0F, -0.2F, 0.2F, kStep);
  lying.width = 7;
  lying.height = 3;
  pipeline.compute(lying, result);
  EXPECT_EQ(result.cloud->height, 1U);
  EXPECT_EQ(result.cloud->width, lying.size());
}

TEST(GreenSegPipeline, RampInsideMaxInclineIsGroundBeyondItNothingIs) {
  for (const float degrees : {25.0F, 40.0F}) {
    Cloud ramp;
    addFloor(ramp, 0.5F, 1.5F, -0.4F, 0.4F, kStep, 0.0F,
             std::tan(degrees * static_cast<float>(M_PI) / 180.0F));
    finishUnorganized(ramp);
    GreenSegPipeline pipeline(sceneParameters());
    GreenSegResult result;
    pipeline.compute(ramp, result);
    const std::size_t ground = result.label_counts[toValue(Label::kGround)];
    if (degrees < 30.0F) {
      ASSERT_TRUE(result.plane_found);
      EXPECT_NEAR(result.plane.inclineDegrees(), degrees, 1e-2);
      // All but the corners, whose quarter discs hold fewer than n_neighbors points.
      EXPECT_EQ(ground + result.label_counts[toValue(Label::kNoise)], ramp.size());
      EXPECT_GT(ground, ramp.size() * 95 / 100);
    } else {
      EXPECT_FALSE(result.plane_found);
      EXPECT_EQ(ground, 0U);
    }
  }
}

TEST(GreenSegPipeline, RejectsInvalidParameters) {
  GreenSegParameters p;
  p.rho_min = 1.5;
  EXPECT_THROW(GreenSegPipeline{p}, std::invalid_argument);
}

}  // namespace
}  // namespace pcl_greenseg::test
