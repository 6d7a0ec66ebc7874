// The voxel path (-search voxel, issue 18) for clouds without a pixel grid, against the
// kd-tree reference on ray-cast scenes made unorganized.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <pcl/point_types.h>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/features/local_surface_estimation.h"
#include "pcl_greenseg/features/voxel_local_surface_estimation.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"
#include "ray_cast_scene.h"

namespace pcl_greenseg::test {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZL>;

const Eigen::Isometry3f kMount = fromXyzRpy(0.0, 0.0, 1.0, 0.0, 45.0, 0.0).cast<float>();

/// The floor seen from 1 m at 45 degrees with a box [1.0, 1.2] x [-0.1, 0.1] x [0, 0.3] and
/// strips without returns 2 cm ([1.60, 1.62]) and 10 cm ([1.90, 2.00]) wide, as one row.
Cloud renderUnorganized(float noise_m) {
  const std::vector<Box> boxes = {{{1.0F, -0.1F, 0.0F}, {1.2F, 0.1F, 0.3F}}};
  const FloorReturns strips = [](float x, float) {
    return !((x > 1.60F && x < 1.62F) || (x > 1.90F && x < 2.00F));
  };
  Cloud camera =
      renderDepth(PinholeImage{320, 240, 280.0F, 159.5F, 119.5F}, kMount, boxes, strips, noise_m);
  camera.width = static_cast<std::uint32_t>(camera.size());
  camera.height = 1;
  return camera;
}

GreenSegResult runPipeline(const Cloud& camera, SearchMethod search) {
  GreenSegParameters parameters;
  parameters.search = search;
  GreenSegPipeline pipeline(parameters);
  pipeline.setExtrinsics(kMount);
  GreenSegResult result;
  pipeline.compute(camera, result);
  return result;
}

TEST(VoxelLocalSurfaceEstimation, AFloorGetsItsNormalAndTheSpheresCount) {
  Cloud camera = renderUnorganized(0.0F);
  auto cloud = pcl::make_shared<Cloud>();
  for (const auto& p : camera) {
    if (!std::isfinite(p.z)) continue;
    pcl::PointXYZL q = p;
    q.getVector3fMap() = kMount * p.getVector3fMap();
    if (q.z < 0.01F && q.x > 0.6F && q.x < 1.5F && std::abs(q.y) < 0.5F) cloud->push_back(q);
  }
  auto all = pcl::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < cloud->size(); ++i) all->push_back(static_cast<pcl::index_t>(i));
  pcl::PointCloud<pcl::Normal> voxel_normals, exact_normals;
  std::vector<std::uint32_t> voxel_counts, exact_counts;
  VoxelLocalSurfaceEstimation<pcl::PointXYZL> voxel;
  voxel.setInputCloud(cloud);
  voxel.setIndices(all);
  voxel.setRadiusSearch(0.05);
  voxel.computeAligned(voxel_normals, &voxel_counts);
  LocalSurfaceEstimation<pcl::PointXYZL> exact;
  exact.setInputCloud(cloud);
  exact.setIndices(all);
  exact.setRadiusSearch(0.05);
  exact.computeAligned(exact_normals, &exact_counts);
  EXPECT_GT(voxel.getVoxelCount(), 1000U);
  EXPECT_LT(voxel.getVoxelCount(), cloud->size() / 2);  // fewer voxels than points
  std::size_t checked = 0;
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const auto& p = (*cloud)[i];
    if (p.x < 0.7F || p.x > 1.4F || std::abs(p.y) > 0.35F) continue;    // a full sphere
    if (p.x > 0.93F && p.x < 1.27F && std::abs(p.y) < 0.17F) continue;  // the box's foot
    ASSERT_TRUE(std::isfinite(voxel_normals[i].normal_z)) << i;
    EXPECT_GT(voxel_normals[i].normal_z, 0.9999F) << i;
    EXPECT_LT(voxel_normals[i].curvature, 1e-4F) << i;
    EXPECT_NEAR(static_cast<double>(voxel_counts[i]), exact_counts[i], 0.15 * exact_counts[i]) << i;
    ++checked;
  }
  EXPECT_GT(checked, 5000U);
}

TEST(VoxelPipeline, AgreesWithTheKdTreeReference) {
  const Cloud camera = renderUnorganized(0.002F);
  const GreenSegResult voxel = runPipeline(camera, SearchMethod::kVoxel);
  const GreenSegResult reference = runPipeline(camera, SearchMethod::kKdTree);
  ASSERT_EQ(voxel.search, "voxel");
  ASSERT_EQ(reference.search, "kdtree");
  std::size_t valid = 0, same = 0, both_ground = 0, either_ground = 0;
  for (std::size_t i = 0; i < reference.cloud->size(); ++i) {
    const Label a = labelFromValue((*reference.cloud)[i].label);
    const Label b = labelFromValue((*voxel.cloud)[i].label);
    ASSERT_EQ(a == Label::kUnknown, b == Label::kUnknown) << i;
    if (a == Label::kUnknown) continue;
    ++valid;
    same += a == b ? 1 : 0;
    both_ground += (a == Label::kGround && b == Label::kGround) ? 1 : 0;
    either_ground += (a == Label::kGround || b == Label::kGround) ? 1 : 0;
  }
  ASSERT_GT(valid, 40000U);
  EXPECT_GE(static_cast<double>(same) / valid, 0.99);
  EXPECT_GE(static_cast<double>(both_ground) / either_ground, 0.99);
}

TEST(VoxelSeededRegionGrowing, BridgesGapsNarrowerThanRgOnly) {
  const GreenSegResult result = runPipeline(renderUnorganized(0.0F), SearchMethod::kVoxel);
  std::size_t beyond_narrow = 0, beyond_wide = 0, box = 0;
  for (const auto& p : *result.cloud) {
    if (p.label != toValue(Label::kGround)) continue;
    if (p.x > 1.62F && p.x < 1.90F) ++beyond_narrow;
    if (p.x > 2.00F) ++beyond_wide;
    if (p.x > 0.998F && p.x < 1.202F && std::abs(p.y) < 0.102F && p.z > 0.01F) ++box;
  }
  EXPECT_GT(beyond_narrow, 300U);  // 2 cm < r_g: the region crosses
  EXPECT_EQ(beyond_wide, 0U);      // 10 cm > r_g: it stops
  EXPECT_EQ(box, 0U);              // the box's walls are rejected, its top above the band
}

TEST(VoxelPipeline, SameLabelsRunAfterRun) {
  const Cloud camera = renderUnorganized(0.002F);
  GreenSegParameters parameters;
  parameters.search = SearchMethod::kVoxel;
  GreenSegPipeline pipeline(parameters);
  pipeline.setExtrinsics(kMount);
  GreenSegResult first, second;
  pipeline.compute(camera, first);
  pipeline.compute(camera, second);
  for (std::size_t i = 0; i < first.cloud->size(); ++i)
    ASSERT_EQ((*first.cloud)[i].label, (*second.cloud)[i].label) << i;
  EXPECT_EQ(first.region_points, second.region_points);
}

}  // namespace
}  // namespace pcl_greenseg::test
