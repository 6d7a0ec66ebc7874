// The two PCL comparators: SacPlaneGroundSegmentation (pcl::SACSegmentation) and
// OrganizedMultiPlaneGroundSegmentation (IntegralImage normals + OMPS), on built clouds with
// exact labels and once on the real mOSD frame learn0.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <pcl/common/transforms.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Geometry>

#include "pcl_greenseg/evaluation/evaluation.h"
#include "pcl_greenseg/filters/range_filter.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "pcl_greenseg/segmentation/ground_plane_fitter.h"
#include "pcl_greenseg/segmentation/organized_multi_plane_ground_segmentation.h"
#include "pcl_greenseg/segmentation/sac_plane_ground_segmentation.h"
#include "synthetic_scenes.h"

namespace pcl_greenseg::test {
namespace {

constexpr std::uint32_t kUntouched = 99;
constexpr std::uint32_t kGround = toValue(Label::kGround);
constexpr std::uint32_t kObstacle = toValue(Label::kObstacle);
constexpr std::uint32_t kAbove = toValue(Label::kAbove);
constexpr std::uint32_t kNoise = toValue(Label::kNoise);

pcl::IndicesPtr allIndices(const Cloud& cloud) {
  auto indices = pcl::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < cloud.size(); ++i) indices->push_back(static_cast<pcl::index_t>(i));
  return indices;
}

std::vector<std::uint32_t> labelsOf(const Cloud& cloud) {
  std::vector<std::uint32_t> labels;
  for (const auto& p : cloud) labels.push_back(p.label);
  return labels;
}

/// Eq. 6 on base_link z without a plane, written out: what "nothing is ground" means.
std::uint32_t noPlaneLabel(float z) {
  if (z > 0.5F) return kAbove;
  if (z > 0.12F) return kObstacle;
  return kNoise;
}

template <typename Segmentation>
Cloud segmentAndLabel(Segmentation& segmentation, const Cloud::ConstPtr& cloud,
                      const pcl::IndicesPtr& indices, pcl::PointIndices& ground,
                      pcl::ModelCoefficients& coefficients, bool& found) {
  segmentation.setParameters(GreenSegParameters{});  // Table 2
  segmentation.setInputCloud(cloud);
  segmentation.setIndices(indices);
  found = segmentation.segment(ground, coefficients);
  Cloud labelled = *cloud;
  segmentation.applyLabels(labelled);
  return labelled;
}

// ---- SacPlaneGroundSegmentation on unorganized built clouds ---------------------------

TEST(SacPlaneGroundSegmentation, FloorWithBoxSplitsByHeightOnTheRefinedPlane) {
  auto cloud = pcl::make_shared<Cloud>();
  addFloor(*cloud, 0.5F, 2.5F, -1.0F, 1.0F, 0.02F);
  const std::size_t floor_end = cloud->size();
  // Face levels 0, 2.5, ..., 30 cm: none within 4 mm of h_ground = 12 cm.
  addBox(*cloud, 1.2F, 1.6F, -0.2F, 0.2F, 0.3F, 0.025F);
  const std::size_t box_end = cloud->size();
  cloud->push_back(point(1.0F, 0.5F, 0.8F));    // above H_robot
  cloud->push_back(point(1.0F, -0.5F, -0.2F));  // 20 cm below the floor
  finishUnorganized(*cloud);
  for (auto& p : *cloud) p.label = kUntouched;

  SacPlaneGroundSegmentation<pcl::PointXYZL> sac;
  pcl::PointIndices ground;
  pcl::ModelCoefficients coefficients;
  bool found = false;
  const Cloud labelled =
      segmentAndLabel(sac, cloud, allIndices(*cloud), ground, coefficients, found);
  ASSERT_TRUE(found);
  ASSERT_TRUE(sac.planeFound());
  ASSERT_EQ(coefficients.values.size(), 4U);
  // The refit takes in the box's lower faces: the plane rises by ~1.5 mm, stays level.
  EXPECT_GT(sac.getPlane().normal.z(), 1.0F - 1e-5F);
  EXPECT_NEAR(sac.getPlane().d, 0.0F, 3e-3F);
  EXPECT_FLOAT_EQ(coefficients.values[2], sac.getPlane().normal.z());

  std::size_t ground_count = 0;
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const float z = (*cloud)[i].z;
    std::uint32_t expected = kGround;
    if (i >= floor_end && i < box_end && z > 0.12F) expected = kObstacle;
    if (i == box_end) expected = kAbove;
    if (i == box_end + 1) expected = kNoise;
    EXPECT_EQ(labelled[i].label, expected) << "point " << i << " z " << z;
    ground_count += expected == kGround ? 1 : 0;
  }
  // Every ground label is an inlier and back: the faces' lower 10 cm are inliers (the band
  // weakness of Base, which this comparator shares).
  EXPECT_EQ(ground.indices.size(), ground_count);
  EXPECT_GT(ground_count, floor_end);
}

TEST(SacPlaneGroundSegmentation, FloorTiltedBeyondMaxInclineIsNoPlane) {
  auto cloud = pcl::make_shared<Cloud>();
  // 40 degrees > theta_max = 30; z runs from -0.2 to 0.64, no point within 1 mm of 0.12 or 0.5.
  addFloor(*cloud, 0.5F, 1.5F, -0.5F, 0.5F, 0.02F, -0.2F, std::tan(40.0F * M_PI / 180.0F));
  finishUnorganized(*cloud);
  SacPlaneGroundSegmentation<pcl::PointXYZL> sac;
  pcl::PointIndices ground;
  pcl::ModelCoefficients coefficients;
  ground.indices = {1, 2, 3};
  coefficients.values = {1.0F};
  bool found = true;
  const Cloud labelled =
      segmentAndLabel(sac, cloud, allIndices(*cloud), ground, coefficients, found);
  EXPECT_FALSE(found);
  EXPECT_FALSE(sac.planeFound());
  EXPECT_TRUE(ground.indices.empty());
  EXPECT_TRUE(coefficients.values.empty());
  std::map<std::uint32_t, int> counts;
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    EXPECT_EQ(labelled[i].label, noPlaneLabel((*cloud)[i].z)) << "point " << i;
    ++counts[labelled[i].label];
  }
  EXPECT_EQ(counts[kGround], 0);
  EXPECT_GT(counts[kNoise], 0);  // all three height classes occur
  EXPECT_GT(counts[kObstacle], 0);
  EXPECT_GT(counts[kAbove], 0);
}

TEST(SacPlaneGroundSegmentation, FloorTiltedWithinMaxInclineIsFoundExactly) {
  auto cloud = pcl::make_shared<Cloud>();
  // z = 0.3 (x - 1) + 0.2 y: incline atan(sqrt(0.13)) = 19.8 degrees.
  for (int i = 0; i <= 50; ++i)
    for (int j = 0; j <= 50; ++j) {
      const float x = 0.5F + 0.02F * static_cast<float>(i);
      const float y = -0.5F + 0.02F * static_cast<float>(j);
      cloud->push_back(point(x, y, 0.3F * (x - 1.0F) + 0.2F * y));
    }
  finishUnorganized(*cloud);
  SacPlaneGroundSegmentation<pcl::PointXYZL> sac;
  pcl::PointIndices ground;
  pcl::ModelCoefficients coefficients;
  bool found = false;
  const Cloud labelled =
      segmentAndLabel(sac, cloud, allIndices(*cloud), ground, coefficients, found);
  ASSERT_TRUE(found);
  const Eigen::Vector3f expected = Eigen::Vector3f(-0.3F, -0.2F, 1.0F).normalized();
  EXPECT_LT((sac.getPlane().normal - expected).norm(), 1e-3F);
  EXPECT_NEAR(sac.getPlane().d, -expected.dot(Eigen::Vector3f(1.0F, 0.0F, 0.0F)), 1e-3F);
  EXPECT_NEAR(sac.getPlane().inclineDegrees(), std::atan(std::sqrt(0.13)) * 180.0 / M_PI, 0.05);
  EXPECT_EQ(ground.indices.size(), cloud->size());
  for (const auto& p : labelled) EXPECT_EQ(p.label, kGround);
}

TEST(SacPlaneGroundSegmentation, IndicesMaskTheFitAndTheLabels) {
  auto cloud = pcl::make_shared<Cloud>();
  addFloor(*cloud, 0.5F, 1.5F, -1.0F, 1.0F, 0.02F);  // 5151 points at z = 0
  const std::size_t floor_end = cloud->size();
  addFloor(*cloud, 1.6F, 3.0F, -1.0F, 1.0F, 0.02F, 0.3F);  // 7171 at z = 0.3: the larger plane
  const std::size_t platform_end = cloud->size();
  cloud->push_back(point(1.0F, 0.0F, 0.3F));  // obstacle on the floor
  cloud->push_back(nanPoint());
  finishUnorganized(*cloud);
  for (auto& p : *cloud) p.label = kUntouched;

  auto indices = pcl::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < floor_end; ++i) indices->push_back(static_cast<pcl::index_t>(i));
  indices->push_back(static_cast<pcl::index_t>(platform_end));
  indices->push_back(static_cast<pcl::index_t>(platform_end + 1));

  SacPlaneGroundSegmentation<pcl::PointXYZL> sac;
  pcl::PointIndices ground;
  pcl::ModelCoefficients coefficients;
  bool found = false;
  const Cloud labelled = segmentAndLabel(sac, cloud, indices, ground, coefficients, found);
  ASSERT_TRUE(found);
  EXPECT_NEAR(sac.getPlane().d, 0.0F, 1e-5F);  // the floor, not the hidden platform
  EXPECT_EQ(ground.indices.size(), floor_end);
  for (std::size_t i = 0; i < floor_end; ++i) EXPECT_EQ(labelled[i].label, kGround) << i;
  for (std::size_t i = floor_end; i < platform_end; ++i)
    EXPECT_EQ(labelled[i].label, kUntouched) << i;
  EXPECT_EQ(labelled[platform_end].label, kObstacle);
  EXPECT_EQ(labelled[platform_end + 1].label, toValue(Label::kUnknown));  // indexed NaN

  // Without the mask RANSAC's plane takes platform points: the mask made the difference.
  SacPlaneGroundSegmentation<pcl::PointXYZL> unmasked;
  segmentAndLabel(unmasked, cloud, allIndices(*cloud), ground, coefficients, found);
  ASSERT_TRUE(found);
  EXPECT_TRUE(std::any_of(ground.indices.begin(), ground.indices.end(), [&](pcl::index_t i) {
    return i >= static_cast<pcl::index_t>(floor_end) && i < static_cast<pcl::index_t>(platform_end);
  }));
}

/// A jittered floor under heavy clutter: RANSAC's samples decide the plane to the last bit.
Cloud::Ptr clutteredFloor() {
  auto cloud = pcl::make_shared<Cloud>();
  addFloor(*cloud, 0.5F, 2.5F, -1.0F, 1.0F, 0.04F);
  std::uint32_t state = 7U;
  for (auto& p : *cloud) {
    state = state * 1664525U + 1013904223U;
    p.z = 0.02F * (static_cast<float>(state >> 8) / static_cast<float>(1U << 24) - 0.5F);
  }
  addScatter(*cloud, 2500, 0.5F, 2.5F, -1.0F, 1.0F, -0.3F, 1.0F);
  addBox(*cloud, 1.2F, 1.6F, -0.2F, 0.2F, 0.3F, 0.025F);
  finishUnorganized(*cloud);
  return cloud;
}

TEST(SacPlaneGroundSegmentation, SameInputSameLabelsAndCoefficients) {
  const Cloud::Ptr cloud = clutteredFloor();
  pcl::PointIndices ground_a, ground_b, ground_c;
  pcl::ModelCoefficients coefficients_a, coefficients_b, coefficients_c;
  bool found = false;
  SacPlaneGroundSegmentation<pcl::PointXYZL> first, second;
  const Cloud a =
      segmentAndLabel(first, cloud, allIndices(*cloud), ground_a, coefficients_a, found);
  ASSERT_TRUE(found);
  const Cloud b =
      segmentAndLabel(first, cloud, allIndices(*cloud), ground_b, coefficients_b, found);
  const Cloud c =
      segmentAndLabel(second, cloud, allIndices(*cloud), ground_c, coefficients_c, found);
  EXPECT_EQ(labelsOf(a), labelsOf(b));
  EXPECT_EQ(labelsOf(a), labelsOf(c));
  EXPECT_EQ(ground_a.indices, ground_b.indices);
  EXPECT_EQ(ground_a.indices, ground_c.indices);
  EXPECT_EQ(coefficients_a.values, coefficients_b.values);  // bit for bit
  EXPECT_EQ(coefficients_a.values, coefficients_c.values);
}

// ---- OrganizedMultiPlaneGroundSegmentation on ray-cast organized clouds ----------------

/// A pinhole camera 0.6 m above the base_link origin, pitched 35 degrees down, 160x120,
/// f = 130; it sees a floor plane (n^T p + d = 0) and optionally one box standing on z = 0.
/// Optionally depth noise of a Kinect-class camera and a largest depth (beyond: holes).
struct RayCastScene {
  int width = 160, height = 120;
  float f = 130.0F, cx = 79.5F, cy = 59.5F;
  double pitch_deg = 35.0;
  Eigen::Vector3f floor_normal = Eigen::Vector3f::UnitZ();
  float floor_d = 0.0F;
  bool box = false;
  Eigen::Vector3f box_lo{1.0F, -0.15F, 0.0F}, box_hi{1.3F, 0.15F, 0.15F};
  bool depth_noise = false;
  float max_depth = std::numeric_limits<float>::infinity();
};

/// The camera's pose in base_link (Eq. 1), what setCameraPose takes.
Eigen::Isometry3f mountOf(const RayCastScene& scene) {
  return fromXyzRpy(0.0, 0.0, 0.6, 0.0, scene.pitch_deg, 0.0).cast<float>();
}

/// Axial depth noise sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2 [m] (Nguyen, Izadi, Lovell 2012,
/// Kinect v1): a standard normal from a fixed LCG, so every run renders the same cloud.
float noisyDepth(float z, std::uint32_t& state) {
  const auto uniform = [&state] {
    state = state * 1664525U + 1013904223U;
    return (static_cast<float>(state >> 8) + 0.5F) / static_cast<float>(1U << 24);
  };
  const float u1 = uniform(), u2 = uniform();
  const float gauss =
      std::sqrt(-2.0F * std::log(u1)) * std::cos(2.0F * static_cast<float>(M_PI) * u2);
  return z + (0.0012F + 0.0019F * (z - 0.4F) * (z - 0.4F)) * gauss;
}

enum class Hit { kNone, kFloor, kBox };

struct Rendered {
  Cloud::Ptr cloud = pcl::make_shared<Cloud>();
  std::vector<Hit> hits;
};

Rendered render(const RayCastScene& scene) {
  const Eigen::Isometry3f mount = mountOf(scene);
  const Eigen::Vector3f origin = mount.translation();
  std::uint32_t noise_state = 11U;
  Rendered out;
  out.cloud->resize(static_cast<std::size_t>(scene.width * scene.height));
  out.cloud->width = static_cast<std::uint32_t>(scene.width);
  out.cloud->height = static_cast<std::uint32_t>(scene.height);
  out.cloud->is_dense = false;
  out.hits.assign(out.cloud->size(), Hit::kNone);
  for (int v = 0; v < scene.height; ++v)
    for (int u = 0; u < scene.width; ++u) {
      const Eigen::Vector3f ray =
          mount.linear() * Eigen::Vector3f((static_cast<float>(u) - scene.cx) / scene.f,
                                           (static_cast<float>(v) - scene.cy) / scene.f, 1.0F);
      float best = std::numeric_limits<float>::infinity();
      Hit hit = Hit::kNone;
      const float along = scene.floor_normal.dot(ray);
      if (along < 0.0F) {
        best = -(scene.floor_normal.dot(origin) + scene.floor_d) / along;
        hit = Hit::kFloor;
      }
      if (scene.box) {  // slab test
        float t_near = 0.0F, t_far = best;
        for (int k = 0; k < 3; ++k) {
          const float a = (scene.box_lo[k] - origin[k]) / ray[k];
          const float b = (scene.box_hi[k] - origin[k]) / ray[k];
          t_near = std::max(t_near, std::min(a, b));
          t_far = std::min(t_far, std::max(a, b));
        }
        if (t_near <= t_far) best = t_near, hit = Hit::kBox;
      }
      // The ray's optical z is 1, so `best` is the depth.
      if (hit != Hit::kNone && scene.depth_noise) best = noisyDepth(best, noise_state);
      if (best > scene.max_depth) hit = Hit::kNone;
      const auto i = static_cast<std::size_t>(v * scene.width + u);
      out.hits[i] = hit;
      (*out.cloud)[i] = hit == Hit::kNone ? nanPoint() : [&] {
        const Eigen::Vector3f p = origin + best * ray;
        return point(p.x(), p.y(), p.z());
      }();
    }
  return out;
}

/// Pixels farther than `margin` (Chebyshev, in pixels) from the image border and from
/// every pixel of the given kind: where the smoothing window sees the floor alone.
std::vector<bool> awayFrom(const Rendered& r, Hit kind, int margin) {
  const int w = static_cast<int>(r.cloud->width), h = static_cast<int>(r.cloud->height);
  std::vector<bool> away(r.hits.size(), false);
  for (int v = margin; v < h - margin; ++v)
    for (int u = margin; u < w - margin; ++u) {
      bool clear = true;
      for (int dv = -margin; dv <= margin && clear; ++dv)
        for (int du = -margin; du <= margin && clear; ++du)
          clear = r.hits[static_cast<std::size_t>((v + dv) * w + u + du)] != kind;
      away[static_cast<std::size_t>(v * w + u)] = clear;
    }
  return away;
}

constexpr int kWindowMargin = 12;  // normal smoothing size 10, plus 2 for the depth-change map

using Omps = OrganizedMultiPlaneGroundSegmentation<pcl::PointXYZL>;

/// Both ways the comparator runs: in the cloud's frame (no pose) and in the camera's.
const char* frameName(bool with_pose) { return with_pose ? "camera frame" : "cloud frame"; }

void setFrame(Omps& omps, const RayCastScene& scene, bool with_pose) {
  if (with_pose)
    omps.setCameraPose(mountOf(scene));
  else
    omps.clearCameraPose();
}

TEST(OrganizedMultiPlaneGroundSegmentation, FloorWithBoxTheFloorRegionIsGround) {
  RayCastScene scene;
  scene.box = true;
  Rendered r = render(scene);
  // Two hand-placed points in the image corners, inside the border strip without normals.
  (*r.cloud)[0] = point(2.5F, 1.0F, 0.8F);
  (*r.cloud)[159] = point(2.5F, -1.0F, -0.2F);
  r.hits[0] = r.hits[159] = Hit::kNone;
  for (auto& p : *r.cloud) p.label = kUntouched;
  const std::vector<bool> clear = awayFrom(r, Hit::kBox, kWindowMargin);

  for (const bool with_pose : {false, true}) {
    SCOPED_TRACE(frameName(with_pose));
    Omps omps;
    setFrame(omps, scene, with_pose);
    pcl::PointIndices ground;
    pcl::ModelCoefficients coefficients;
    bool found = false;
    const Cloud labelled =
        segmentAndLabel(omps, r.cloud, allIndices(*r.cloud), ground, coefficients, found);
    ASSERT_TRUE(found);
    EXPECT_LT((omps.getPlane().normal - Eigen::Vector3f::UnitZ()).norm(), 1e-3F);
    EXPECT_NEAR(omps.getPlane().d, 0.0F, 1e-3F);
    EXPECT_EQ(labelled[0].label, kAbove);
    EXPECT_EQ(labelled[159].label, kNoise);
    // The floor's normals face up, in the frame they were estimated in: towards the view
    // point 1 km up in base_link, towards the camera (above the floor) in its own frame.
    const Eigen::Vector3f up =
        with_pose ? Eigen::Vector3f(mountOf(scene).linear().transpose() * Eigen::Vector3f::UnitZ())
                  : Eigen::Vector3f::UnitZ();

    std::size_t box_pixels = 0, clear_floor = 0, halo = 0, halo_ground = 0;
    for (std::size_t i = 0; i < r.hits.size(); ++i) {
      if (r.hits[i] == Hit::kBox) {
        ++box_pixels;
        EXPECT_EQ(labelled[i].label, kObstacle)
            << "box pixel " << i;  // every face, even below h_ground
      } else if (r.hits[i] == Hit::kFloor && clear[i]) {
        ++clear_floor;
        EXPECT_EQ(labelled[i].label, kGround) << "floor pixel " << i;
        EXPECT_LT((omps.getNormals()[i].getNormalVector3fMap() - up).norm(), 1e-3F) << i;
      } else if (r.hits[i] == Hit::kFloor) {
        // Border strip and the box's halo: ground where the region reached, else in-band
        // obstacle.
        ++halo;
        halo_ground += labelled[i].label == kGround ? 1 : 0;
        EXPECT_TRUE(labelled[i].label == kGround || labelled[i].label == kObstacle) << i;
      }
    }
    EXPECT_GT(box_pixels, 500U);
    EXPECT_GT(clear_floor, 8000U);
    std::printf("OMPS built scene, %s: %zu box pixels, %zu clear floor, halo %zu (%zu ground)\n",
                frameName(with_pose), box_pixels, clear_floor, halo, halo_ground);
  }
}

TEST(OrganizedMultiPlaneGroundSegmentation, FloorTiltedBeyondMaxInclineIsNoPlane) {
  RayCastScene scene;
  // 40 degrees about y through (1.5, 0, 0): rises away from the camera.
  scene.floor_normal =
      Eigen::AngleAxisf(-40.0F * static_cast<float>(M_PI) / 180.0F, Eigen::Vector3f::UnitY()) *
      Eigen::Vector3f::UnitZ();
  scene.floor_d = -scene.floor_normal.dot(Eigen::Vector3f(1.5F, 0.0F, 0.0F));
  const Rendered r = render(scene);
  for (const bool with_pose : {false, true}) {
    SCOPED_TRACE(frameName(with_pose));
    Omps omps;
    setFrame(omps, scene, with_pose);
    pcl::PointIndices ground;
    pcl::ModelCoefficients coefficients;
    bool found = true;
    const Cloud labelled =
        segmentAndLabel(omps, r.cloud, allIndices(*r.cloud), ground, coefficients, found);
    EXPECT_FALSE(found);
    EXPECT_FALSE(omps.planeFound());
    EXPECT_TRUE(ground.indices.empty());
    EXPECT_TRUE(coefficients.values.empty());
    std::size_t hits = 0;
    for (std::size_t i = 0; i < r.hits.size(); ++i) {
      if (r.hits[i] == Hit::kNone) continue;
      ++hits;
      EXPECT_EQ(labelled[i].label, noPlaneLabel((*r.cloud)[i].z)) << i;
    }
    EXPECT_EQ(hits, r.hits.size());
  }
}

TEST(OrganizedMultiPlaneGroundSegmentation, FloorTiltedWithinMaxInclineIsFound) {
  RayCastScene scene;
  // n = (-0.242, -0.242, 0.940): rises away from the camera and to the left. (A floor that
  // falls away is seen at grazing angles, where the height steps between pixels break
  // IntegralImage's windows.)
  const Eigen::Vector3f axis = Eigen::Vector3f(1.0F, -1.0F, 0.0F).normalized();
  scene.floor_normal =
      Eigen::AngleAxisf(20.0F * static_cast<float>(M_PI) / 180.0F, axis) * Eigen::Vector3f::UnitZ();
  scene.floor_d = 0.0F;
  const Rendered r = render(scene);
  for (const bool with_pose : {false, true}) {
    SCOPED_TRACE(frameName(with_pose));
    Omps omps;
    setFrame(omps, scene, with_pose);
    pcl::PointIndices ground;
    pcl::ModelCoefficients coefficients;
    bool found = false;
    const Cloud labelled =
        segmentAndLabel(omps, r.cloud, allIndices(*r.cloud), ground, coefficients, found);
    ASSERT_TRUE(found);
    // With the pose the plane was fitted in the camera frame and carried back (Eq. 1).
    EXPECT_LT((omps.getPlane().normal - scene.floor_normal).norm(), 1e-3F);
    EXPECT_NEAR(omps.getPlane().d, 0.0F, 1e-3F);
    EXPECT_NEAR(omps.getPlane().inclineDegrees(), 20.0, 0.05);
    // The whole image is one plane: every pixel with a normal is in the region.
    const auto w = static_cast<int>(r.cloud->width), h = static_cast<int>(r.cloud->height);
    for (int v = kWindowMargin; v < h - kWindowMargin; ++v)
      for (int u = kWindowMargin; u < w - kWindowMargin; ++u)
        EXPECT_EQ(labelled[static_cast<std::size_t>(v * w + u)].label, kGround) << u << "," << v;
  }
}

TEST(OrganizedMultiPlaneGroundSegmentation, IndicesHidePixelsFromPcl) {
  RayCastScene scene;
  scene.box = true;
  Rendered r = render(scene);
  for (auto& p : *r.cloud) p.label = kUntouched;
  // Only the lower 70 rows (the near floor, the box) are valid.
  auto indices = pcl::make_shared<pcl::Indices>();
  const int w = static_cast<int>(r.cloud->width);
  constexpr int kFirstRow = 50;
  for (std::size_t i = static_cast<std::size_t>(kFirstRow * w); i < r.cloud->size(); ++i)
    indices->push_back(static_cast<pcl::index_t>(i));
  const std::vector<bool> clear = awayFrom(r, Hit::kBox, kWindowMargin);

  for (const bool with_pose : {false, true}) {
    SCOPED_TRACE(frameName(with_pose));
    Omps omps;
    setFrame(omps, scene, with_pose);
    pcl::PointIndices ground;
    pcl::ModelCoefficients coefficients;
    bool found = false;
    const Cloud labelled = segmentAndLabel(omps, r.cloud, indices, ground, coefficients, found);
    ASSERT_TRUE(found);
    ASSERT_FALSE(ground.indices.empty());
    EXPECT_GE(ground.indices.front(), kFirstRow * w);  // the region never saw the hidden rows
    for (std::size_t i = 0; i < r.hits.size(); ++i) {
      const int v = static_cast<int>(i) / w;
      if (v < kFirstRow) {
        EXPECT_EQ(labelled[i].label, kUntouched) << i;
      } else if (r.hits[i] == Hit::kBox) {
        EXPECT_EQ(labelled[i].label, kObstacle) << i;
      } else if (clear[i] && v >= kFirstRow + kWindowMargin) {
        EXPECT_EQ(labelled[i].label, kGround) << i;
      }
    }
    // The hidden rows are hidden from the normals too: the mask edge has none.
    EXPECT_TRUE(
        std::isnan(omps.getNormals()[static_cast<std::size_t>(kFirstRow * w + 80)].normal_z));
  }
}

TEST(OrganizedMultiPlaneGroundSegmentation, SameInputSameLabelsAcrossFramesAndCopies) {
  RayCastScene with_box;
  with_box.box = true;
  RayCastScene tilted;
  tilted.floor_normal =
      Eigen::AngleAxisf(0.2F, Eigen::Vector3f::UnitX()) * Eigen::Vector3f::UnitZ();
  const Rendered a = render(with_box), b = render(tilted);
  for (const bool with_pose : {false, true}) {
    SCOPED_TRACE(frameName(with_pose));
    Omps omps;
    setFrame(omps, with_box, with_pose);  // both scenes share the mount
    pcl::PointIndices ground_first, ground_other, ground_again;
    pcl::ModelCoefficients coefficients_first, coefficients_other, coefficients_again;
    bool found = false;
    const Cloud first = segmentAndLabel(omps, a.cloud, allIndices(*a.cloud), ground_first,
                                        coefficients_first, found);
    ASSERT_TRUE(found);
    // Another frame through the same object, then the first again: the buffers it reuses
    // (PCL's component labels among them) must not carry anything over.
    segmentAndLabel(omps, b.cloud, allIndices(*b.cloud), ground_other, coefficients_other, found);
    ASSERT_TRUE(found);
    EXPECT_NE(ground_other.indices, ground_first.indices);
    const Cloud again = segmentAndLabel(omps, a.cloud, allIndices(*a.cloud), ground_again,
                                        coefficients_again, found);
    EXPECT_EQ(labelsOf(first), labelsOf(again));
    EXPECT_EQ(ground_first.indices, ground_again.indices);
    EXPECT_EQ(coefficients_first.values, coefficients_again.values);

    Omps copy(omps);
    EXPECT_EQ(copy.hasCameraPose(), with_pose);
    pcl::PointIndices ground_copy;
    pcl::ModelCoefficients coefficients_copy;
    const Cloud copied =
        segmentAndLabel(copy, a.cloud, allIndices(*a.cloud), ground_copy, coefficients_copy, found);
    EXPECT_EQ(labelsOf(first), labelsOf(copied));
    EXPECT_EQ(coefficients_first.values, coefficients_copy.values);
  }
}

/// Normals as bits, so NaN compares equal to NaN and nothing else.
std::vector<std::uint32_t> normalBits(const pcl::PointCloud<pcl::Normal>& normals) {
  std::vector<std::uint32_t> bits;
  for (const auto& n : normals)
    for (const float c : {n.normal_x, n.normal_y, n.normal_z, n.curvature}) {
      std::uint32_t b = 0;
      std::memcpy(&b, &c, sizeof b);
      bits.push_back(b);
    }
  return bits;
}

// Issue 7 (fuzzing): PCL 1.13's IntegralImage2D::setInput grows its buffers but never
// shrinks its row stride, so a smaller frame after a larger one read out of bounds and got
// wrong normals. A reused object must give what a fresh one gives, bit for bit.
TEST(OrganizedMultiPlaneGroundSegmentation, SmallerFrameAfterALargerOneAsAFreshObject) {
  RayCastScene large;
  large.box = true;
  RayCastScene small = large;
  small.width = 64, small.height = 48, small.f = 52.0F, small.cx = 31.5F, small.cy = 23.5F;
  const Rendered a = render(large), b = render(small);
  for (const bool with_pose : {false, true}) {
    SCOPED_TRACE(frameName(with_pose));
    Omps reused, fresh;
    setFrame(reused, large, with_pose);
    setFrame(fresh, small, with_pose);
    pcl::PointIndices ground_large, ground_reused, ground_fresh;
    pcl::ModelCoefficients coefficients_large, coefficients_reused, coefficients_fresh;
    bool found = false;
    segmentAndLabel(reused, a.cloud, allIndices(*a.cloud), ground_large, coefficients_large, found);
    ASSERT_TRUE(found);
    const Cloud after_large = segmentAndLabel(reused, b.cloud, allIndices(*b.cloud), ground_reused,
                                              coefficients_reused, found);
    const Cloud alone = segmentAndLabel(fresh, b.cloud, allIndices(*b.cloud), ground_fresh,
                                        coefficients_fresh, found);
    EXPECT_EQ(normalBits(reused.getNormals()), normalBits(fresh.getNormals()));
    EXPECT_EQ(labelsOf(after_large), labelsOf(alone));
    EXPECT_EQ(ground_reused.indices, ground_fresh.indices);
    EXPECT_EQ(coefficients_reused.values, coefficients_fresh.values);
  }
}

TEST(OrganizedMultiPlaneGroundSegmentation, ClearingThePoseRunsInTheCloudFrameAgain) {
  RayCastScene scene;
  scene.box = true;
  const Rendered r = render(scene);
  pcl::PointIndices ground_plain, ground_posed, ground_cleared;
  pcl::ModelCoefficients coefficients_plain, coefficients_posed, coefficients_cleared;
  bool found = false;
  Omps plain;
  segmentAndLabel(plain, r.cloud, allIndices(*r.cloud), ground_plain, coefficients_plain, found);
  ASSERT_TRUE(found);
  Omps omps;
  omps.setCameraPose(mountOf(scene));
  EXPECT_TRUE(omps.hasCameraPose());
  segmentAndLabel(omps, r.cloud, allIndices(*r.cloud), ground_posed, coefficients_posed, found);
  ASSERT_TRUE(found);
  // The two frames differ (other normals at the box's edges, other plane rounding) ...
  EXPECT_TRUE(ground_posed.indices != ground_plain.indices ||
              coefficients_posed.values != coefficients_plain.values);
  // ... and clearing the pose gives the cloud frame's result to the bit.
  omps.clearCameraPose();
  EXPECT_FALSE(omps.hasCameraPose());
  segmentAndLabel(omps, r.cloud, allIndices(*r.cloud), ground_cleared, coefficients_cleared, found);
  EXPECT_EQ(ground_cleared.indices, ground_plain.indices);
  EXPECT_EQ(coefficients_cleared.values, coefficients_plain.values);
}

TEST(OrganizedMultiPlaneGroundSegmentation, CameraFrameLosesTheGrazingFarFloorToDepthSteps) {
  // A level floor out to 6 m (a Kinect's range), 15 degrees down, with the depth noise of a
  // Kinect-class camera. The camera frame's t z^2 would tolerate that noise far out, but
  // before OMPS compares anything IntegralImage's depth-change borders (factor (z + 1) 2)
  // cut the floor where it is seen at grazing angles: the depth step between image rows
  // grows as z^2 / h (~0.2 m a row at 4 m from 0.6 m up), so the far floor gets no normals
  // and joins no region. In the cloud frame the same rows step in height by millimetres.
  RayCastScene scene;
  scene.pitch_deg = 15.0;
  scene.depth_noise = true;
  scene.max_depth = 6.0F;
  const Rendered r = render(scene);
  const Eigen::Isometry3f camera_to_base = mountOf(scene);
  const Eigen::Vector3f camera = camera_to_base.translation();
  const Eigen::Vector3f axis = camera_to_base.linear().col(2);
  std::size_t far = 0, near = 0;
  std::size_t far_ground[2] = {0, 0}, far_normals[2] = {0, 0}, near_ground[2] = {0, 0};
  for (const bool with_pose : {false, true}) {
    SCOPED_TRACE(frameName(with_pose));
    Omps omps;
    setFrame(omps, scene, with_pose);
    pcl::PointIndices ground;
    pcl::ModelCoefficients coefficients;
    bool found = false;
    const Cloud labelled =
        segmentAndLabel(omps, r.cloud, allIndices(*r.cloud), ground, coefficients, found);
    ASSERT_TRUE(found);
    EXPECT_GT(omps.getPlane().normal.z(), std::cos(1.0F * static_cast<float>(M_PI) / 180.0F));
    EXPECT_NEAR(omps.getPlane().d, 0.0F, 0.01F);
    far = near = 0;
    const auto w = static_cast<int>(r.cloud->width), h = static_cast<int>(r.cloud->height);
    for (int v = kWindowMargin; v < h - kWindowMargin; ++v)
      for (int u = kWindowMargin; u < w - kWindowMargin; ++u) {
        const auto i = static_cast<std::size_t>(v * w + u);
        if (r.hits[i] != Hit::kFloor) continue;
        const float depth = ((*r.cloud)[i].getVector3fMap() - camera).dot(axis);
        const bool is_ground = labelled[i].label == kGround;
        if (depth > 4.0F) {
          ++far;
          far_ground[with_pose] += is_ground ? 1 : 0;
          far_normals[with_pose] += std::isfinite(omps.getNormals()[i].normal_z) ? 1 : 0;
        }
        if (depth < 2.0F) ++near, near_ground[with_pose] += is_ground ? 1 : 0;
      }
  }
  std::printf(
      "OMPS noisy floor: beyond 4 m %zu pixels, with normals %zu / %zu, ground %zu / %zu "
      "(cloud / camera frame); within 2 m %zu, ground %zu / %zu\n",
      far, far_normals[0], far_normals[1], far_ground[0], far_ground[1], near, near_ground[0],
      near_ground[1]);
  ASSERT_GT(far, 800U);
  ASSERT_GT(near, 5000U);
  // Measured at the commit of this test: far 856 pixels, normals 448 / 0, ground 432 / 0;
  // near 5762, ground 5760 / 5760.
  EXPECT_GT(far_ground[0], far / 3);
  EXPECT_EQ(far_ground[1], 0U);
  EXPECT_LT(far_normals[1], far / 10);
  EXPECT_GT(near_ground[0], near - near / 100);
  EXPECT_GT(near_ground[1], near - near / 100);
}

// Issue 7 (fuzzing): PCL 1.13's IntegralImageNormalEstimation skips a border of
// normal-smoothing-size pixels with unsigned loops; on an image 9 rows high they wrap and
// write far outside the normals (a SEGV on the pipeline fuzzer's 64 x 9 frame).
TEST(OrganizedMultiPlaneGroundSegmentation, ImagesSmallerThanTheSmoothingWindowAreRefused) {
  RayCastScene strip;
  strip.width = 64, strip.height = 9, strip.f = 52.0F, strip.cx = 31.5F, strip.cy = 4.0F;
  const Rendered r = render(strip);
  Omps omps;
  ASSERT_EQ(omps.minimumImageSide(), 21U);  // smoothing size 10: 10 + 1 + 10
  pcl::PointIndices ground;
  pcl::ModelCoefficients coefficients;
  ground.indices = {1};
  coefficients.values = {0.0F, 0.0F, 1.0F, 0.0F};
  omps.setInputCloud(r.cloud);
  EXPECT_FALSE(omps.segment(ground, coefficients));
  EXPECT_FALSE(omps.planeFound());
  EXPECT_TRUE(ground.indices.empty());
  EXPECT_TRUE(coefficients.values.empty());

  // 21 x 21 is the smallest image it takes; a smaller window takes a smaller one.
  RayCastScene square;
  square.width = square.height = 21, square.f = 17.0F, square.cx = square.cy = 10.0F;
  const Rendered q = render(square);
  omps.setInputCloud(q.cloud);
  omps.segment(ground, coefficients);  // runs (a 21 x 21 floor is below min_inliers 1000)
  omps.setNormalSmoothingSize(3.0F);
  EXPECT_EQ(omps.minimumImageSide(), 7U);
  omps.setInputCloud(r.cloud);
  omps.setMinInliers(50);
  EXPECT_TRUE(omps.segment(ground, coefficients));
}

TEST(OrganizedMultiPlaneGroundSegmentation, UnorganizedInputFailsWithClearedOutputs) {
  auto cloud = pcl::make_shared<Cloud>();
  addFloor(*cloud, 0.5F, 1.5F, -0.5F, 0.5F, 0.02F);
  finishUnorganized(*cloud);
  OrganizedMultiPlaneGroundSegmentation<pcl::PointXYZL> omps;
  omps.setInputCloud(cloud);
  pcl::PointIndices ground;
  pcl::ModelCoefficients coefficients;
  ground.indices = {1, 2};
  coefficients.values = {0.0F, 0.0F, 1.0F, 0.0F};
  EXPECT_FALSE(omps.segment(ground, coefficients));
  EXPECT_FALSE(omps.planeFound());
  EXPECT_TRUE(ground.indices.empty());
  EXPECT_TRUE(coefficients.values.empty());
}

// ---- the real frame learn0 (Kinect v1, 640x480) in base_link ---------------------------

TEST(PclComparators, RealFrameLearn0AgreesWithTheBaseStagePlane) {
  const std::string data = std::string(PCL_GREENSEG_TEST_DATA_DIR) + "/mosd";
  PCDCloud file;
  Cloud camera;
  std::string error;
  ASSERT_TRUE(loadPCD(data + "/learn0.pcd", file, error)) << error;
  ASSERT_TRUE(toXYZL(file.blob, camera, error)) << error;
  std::vector<std::uint32_t> truth;
  ASSERT_TRUE(readLabelField(file.blob, "label", truth, error)) << error;
  std::map<std::string, Extrinsics> table;
  ASSERT_TRUE(loadExtrinsicsTable(data + "/extrinsics_calibrated.txt", table, error)) << error;
  const Eigen::Isometry3f mount = table.at("learn0.pcd").cast<float>();

  // Eq. 1 and Eq. 2 as the pipeline does them.
  auto cloud = pcl::make_shared<Cloud>();
  pcl::transformPointCloud(camera, *cloud, mount.matrix());
  ASSERT_TRUE(cloud->isOrganized());
  const GreenSegParameters parameters;
  RangeFilter<pcl::PointXYZL> range;
  range.setParameters(parameters);
  range.setCameraPose(mount);
  range.setInputCloud(cloud);
  auto valid = pcl::make_shared<pcl::Indices>();
  range.filter(*valid);

  GroundPlaneFitter<pcl::PointXYZL> base;
  base.setParameters(parameters);
  base.setInputCloud(cloud);
  base.setIndices(valid);
  pcl::PointIndices base_ground;
  pcl::ModelCoefficients base_coefficients;
  ASSERT_TRUE(base.segment(base_ground, base_coefficients));

  SacPlaneGroundSegmentation<pcl::PointXYZL> sac;
  OrganizedMultiPlaneGroundSegmentation<pcl::PointXYZL> omps;
  pcl::PointIndices ground;
  pcl::ModelCoefficients coefficients;
  bool found = false;
  const Cloud sac_labels = segmentAndLabel(sac, cloud, valid, ground, coefficients, found);
  ASSERT_TRUE(found);
  const Cloud omps_labels = segmentAndLabel(omps, cloud, valid, ground, coefficients, found);
  ASSERT_TRUE(found);

  const auto degreesBetween = [](const GroundPlane& a, const GroundPlane& b) {
    return std::acos(std::min(1.0F, a.normal.dot(b.normal))) * 180.0 / M_PI;
  };
  // Share of the valid table points (mOSD truth 1-9) each labels ground, and of the valid
  // object points (truth >= 20) it labels ground.
  const auto shares = [&](const Cloud& labelled, double& table, double& objects) {
    std::size_t table_n = 0, table_g = 0, object_n = 0, object_g = 0;
    for (const auto i : *valid) {
      const auto k = static_cast<std::size_t>(i);
      const bool is_ground = labelled[k].label == kGround;
      if (truth[k] >= 1 && truth[k] <= 9) ++table_n, table_g += is_ground ? 1 : 0;
      if (truth[k] >= 20) ++object_n, object_g += is_ground ? 1 : 0;
    }
    table = static_cast<double>(table_g) / static_cast<double>(table_n);
    objects = static_cast<double>(object_g) / static_cast<double>(object_n);
  };
  double sac_table = 0, sac_objects = 0, omps_table = 0, omps_objects = 0;
  shares(sac_labels, sac_table, sac_objects);
  shares(omps_labels, omps_table, omps_objects);
  const double sac_angle = degreesBetween(sac.getPlane(), base.getPlane());
  const double omps_angle = degreesBetween(omps.getPlane(), base.getPlane());
  std::printf(
      "learn0: %zu valid; angle to base plane: sac %.3f deg (d %+.4f vs %+.4f), omps %.3f deg "
      "(d %+.4f); table points ground: sac %.4f omps %.4f; object points ground: sac %.4f "
      "omps %.4f\n",
      valid->size(), sac_angle, sac.getPlane().d, base.getPlane().d, omps_angle, omps.getPlane().d,
      sac_table, omps_table, sac_objects, omps_objects);
  // Thresholds a margin from what was measured at the commit of this test: angles 0.03 and
  // 0.60 degrees; table points ground 1.000 (sac) and 0.855 (omps); object points ground
  // 0.330 and 0.000.
  EXPECT_LT(sac_angle, 0.5);
  EXPECT_LT(omps_angle, 2.0);
  EXPECT_NEAR(sac.getPlane().d, base.getPlane().d, 0.005F);
  EXPECT_NEAR(omps.getPlane().d, base.getPlane().d, 0.02F);
  EXPECT_GT(sac_table, 0.99);
  EXPECT_GT(omps_table, 0.80);
  // The plane band calls the objects' lower 12 cm ground, as Base does; OMPS's region
  // stops at their feet.
  EXPECT_GT(sac_objects, 0.2);
  EXPECT_LT(omps_objects, 0.01);
}

}  // namespace
}  // namespace pcl_greenseg::test
