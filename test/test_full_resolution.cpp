// decimation > 1: what the lattice takes from the full-resolution cloud (issue 18) — the
// thin spheres of the far floor (FullResolutionSphereRefinement) and the region's links
// through the pixels between two lattice samples (OrganizedSeededRegionGrowing).

#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/features/full_resolution_sphere_refinement.h"
#include "pcl_greenseg/features/local_surface_estimation.h"
#include "pcl_greenseg/segmentation/organized_seeded_region_growing.h"

namespace pcl_greenseg::test {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZL>;
using Refinement = FullResolutionSphereRefinement<pcl::PointXYZL>;

/// A bumpy, tilted 40 x 40 patch at 5 mm spacing, every pixel valid.
Cloud bumpyPatch() {
  Cloud cloud(40, 40);
  for (int v = 0; v < 40; ++v) {
    for (int u = 0; u < 40; ++u) {
      auto& p = cloud.at(u, v);
      p.x = 0.005F * static_cast<float>(u);
      p.y = 0.005F * static_cast<float>(v);
      p.z = 0.1F * p.x + 0.004F * std::sin(37.0F * p.x) * std::cos(23.0F * p.y);
      p.label = 0;
    }
  }
  return cloud;
}

/// Spheres of r = 5 cm with at least 30 neighbours on `cloud` (S = 2); the cloud and mask
/// must outlive the refinement's calls.
void onPatch(Refinement& refinement, const Cloud& cloud, const std::vector<std::uint8_t>& valid) {
  refinement.setFullResolution(cloud, valid, 2);
  refinement.setRadius(0.05F);
  refinement.setMinNeighbours(30);
}

TEST(FullResolutionSphereRefinement, SphereAtIsTheKdTreeSphere) {
  const Cloud cloud = bumpyPatch();
  const std::vector<std::uint8_t> valid(cloud.size(), 1);
  Refinement refinement;
  onPatch(refinement, cloud, valid);

  LocalSurfaceEstimation<pcl::PointXYZL> reference;
  reference.setInputCloud(pcl::make_shared<Cloud>(cloud));
  reference.setRadiusSearch(0.05);
  reference.setMinNeighbours(30);
  pcl::PointCloud<pcl::Normal> expected;
  reference.computeAligned(expected);
  const auto& counts = reference.getNeighbourCounts();

  for (const int i : {0, 20 * 40 + 20, 39 * 40 + 5, 12 * 40 + 33}) {
    pcl::Normal normal;
    const std::uint32_t count = refinement.sphereAt(i % 40, i / 40, 40, 40, normal);
    EXPECT_EQ(static_cast<int>(count), counts[static_cast<std::size_t>(i)]) << i;
    EXPECT_NEAR(normal.normal_x, expected[i].normal_x, 1e-5F) << i;
    EXPECT_NEAR(normal.normal_y, expected[i].normal_y, 1e-5F) << i;
    EXPECT_NEAR(normal.normal_z, expected[i].normal_z, 1e-5F) << i;
    EXPECT_NEAR(normal.curvature, expected[i].curvature, 1e-6F) << i;
  }
}

TEST(FullResolutionSphereRefinement, SphereAtKeepsToPValidAndNeedsNNeighbours) {
  const Cloud cloud = bumpyPatch();
  std::vector<std::uint8_t> valid(cloud.size(), 1);
  Refinement refinement;
  onPatch(refinement, cloud, valid);
  pcl::Normal normal;
  const std::uint32_t all = refinement.sphereAt(20, 20, 40, 40, normal);
  ASSERT_TRUE(std::isfinite(normal.normal_z));
  for (std::size_t i = 0; i < valid.size(); i += 2) valid[i] = 0;  // every other column
  refinement.setFullResolution(cloud, valid, 2);                   // the copies are made anew
  const std::uint32_t half = refinement.sphereAt(20, 20, 40, 40, normal);
  EXPECT_LT(half, all);
  EXPECT_GT(half, all / 3);
  refinement.setMinNeighbours(static_cast<int>(half) + 1);
  EXPECT_EQ(refinement.sphereAt(20, 20, 40, 40, normal), half);
  EXPECT_TRUE(std::isnan(normal.normal_z));  // too few neighbours: no surface
}

TEST(FullResolutionSphereRefinement, ASampledSphereSumsEveryKthRowAndCountsItKTimes) {
  const Cloud cloud = bumpyPatch();
  const std::vector<std::uint8_t> valid(cloud.size(), 1);
  Refinement refinement;
  onPatch(refinement, cloud, valid);
  pcl::Normal every, sampled;
  const std::uint32_t all = refinement.sphereAt(20, 20, 40, 40, every);
  const std::uint32_t rows = refinement.sphereAt(20, 20, 40, 40, sampled, 3);
  // Rows 20 +- 3k of the disk of 10 pixels' radius, each counted 3 times: within 5 % of the
  // full count, and not it.
  EXPECT_EQ(rows % 3, 0U);
  EXPECT_NEAR(static_cast<double>(rows), static_cast<double>(all), 0.05 * all);
  EXPECT_NE(rows, all);  // not the full sum
  EXPECT_GT(sampled.normal_z * every.normal_z, 0.0F);
  const float cosine = sampled.normal_x * every.normal_x + sampled.normal_y * every.normal_y +
                       sampled.normal_z * every.normal_z;
  EXPECT_GT(std::abs(cosine), 0.999F);  // the same tilted plane, bumps aside
  EXPECT_NEAR(sampled.curvature, every.curvature, 0.01F);
  // Step 1 is the full sphere, bit for bit.
  pcl::Normal one;
  EXPECT_EQ(refinement.sphereAt(20, 20, 40, 40, one, 1), all);
  EXPECT_EQ(one.normal_x, every.normal_x);
  EXPECT_EQ(one.curvature, every.curvature);
}

TEST(FullResolutionSphereRefinement, EverySecondColumnSumsTheCentresParityAndCountsItTwice) {
  const Cloud cloud = bumpyPatch();
  std::vector<std::uint8_t> valid(cloud.size(), 1);
  Refinement refinement;
  onPatch(refinement, cloud, valid);
  pcl::Normal every, sampled;
  const std::uint32_t all = refinement.sphereAt(21, 20, 40, 40, every);
  const std::uint32_t columns = refinement.sphereAt(21, 20, 40, 40, sampled, 1, 2);
  EXPECT_EQ(columns % 2, 0U);
  EXPECT_NEAR(static_cast<double>(columns), static_cast<double>(all), 0.05 * all);
  const float cosine = sampled.normal_x * every.normal_x + sampled.normal_y * every.normal_y +
                       sampled.normal_z * every.normal_z;
  EXPECT_GT(std::abs(cosine), 0.999F);
  EXPECT_NEAR(sampled.curvature, every.curvature, 0.01F);
  // Only the centre's parity counts: with the odd columns (the centre's) out of P_valid,
  // the sphere of an odd centre holds nothing, that of an even one every sample it had.
  for (std::size_t i = 1; i < valid.size(); i += 2) valid[i] = 0;
  refinement.setFullResolution(cloud, valid, 2);
  pcl::Normal none, even;
  EXPECT_EQ(refinement.sphereAt(21, 20, 40, 40, none, 1, 2), 0U);
  EXPECT_TRUE(std::isnan(none.normal_z));
  EXPECT_EQ(refinement.sphereAt(20, 20, 40, 40, even, 1, 2),
            2 * refinement.sphereAt(20, 20, 40, 40, even, 1, 1));
}

TEST(FullResolutionSphereRefinement, DiskRowsFollowTheViewingAngle) {
  constexpr float kF = 300.0F, kR = 0.05F;
  const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  // Looking straight down from 1 m: the disk is seen whole, 2 r f / z rows.
  Eigen::Isometry3f down = Eigen::Isometry3f::Identity();
  down.linear() = Eigen::AngleAxisf(3.14159265F, Eigen::Vector3f::UnitX()).toRotationMatrix();
  down.translation() = Eigen::Vector3f(0.0F, 0.0F, 1.0F);
  OrganizedProjection above;
  above.set(kF, kF, 100.0F, 100.0F, down);
  EXPECT_NEAR(Refinement::diskRows(above, Eigen::Vector3f::Zero(), up, kR), 2 * kR * kF / 1.0F,
              1e-3F);
  // Looking level from 0.5 m (optical y down = -z): a floor point 2 m ahead is foreshortened
  // by h / z, 2 r f h / z^2 rows.
  Eigen::Isometry3f level = Eigen::Isometry3f::Identity();
  level.linear() << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // optical x, y, z = base x, -z, y
  level.translation() = Eigen::Vector3f(0.0F, 0.0F, 0.5F);
  OrganizedProjection ahead;
  ahead.set(kF, kF, 100.0F, 100.0F, level);
  EXPECT_NEAR(Refinement::diskRows(ahead, Eigen::Vector3f(0.0F, 2.0F, 0.0F), up, kR),
              2 * kR * kF * 0.5F / (2.0F * 2.0F), 1e-3F);
}

TEST(FullResolutionSphereRefinement, RefinesOnlyTheThinDisks) {
  // A floor ray-cast into a 40 x 40 image seen level from 0.5 m (f 300 px, the principal
  // point far above the image): depth 2.14 m in its top row, 1.39 m in its bottom one.
  constexpr float kF = 300.0F, kCx = 20.0F, kCy = -70.0F, kHeight = 0.5F;
  Eigen::Isometry3f level = Eigen::Isometry3f::Identity();
  level.linear() << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // optical x, y, z = base x, -z, y
  level.translation() = Eigen::Vector3f(0.0F, 0.0F, kHeight);
  Cloud full(40, 40);
  for (int v = 0; v < 40; ++v)
    for (int u = 0; u < 40; ++u) {
      const float z = kF * kHeight / (static_cast<float>(v) - kCy);
      const Eigen::Vector3f ray((static_cast<float>(u) - kCx) / kF,
                                (static_cast<float>(v) - kCy) / kF, 1.0F);
      full.at(u, v).getVector3fMap() = level * (z * ray);
    }
  Cloud lattice(20, 20);
  for (int v = 0; v < 20; ++v)
    for (int u = 0; u < 20; ++u) lattice.at(u, v) = full.at(2 * u, 2 * v);
  OrganizedProjection projection;  // the lattice's: pixel (i, j) is pixel (2 i, 2 j)
  projection.set(kF / 2, kF / 2, kCx / 2, kCy / 2, level, 0.0F);
  const std::vector<std::uint8_t> valid(full.size(), 1);
  Refinement refinement;
  refinement.setFullResolution(full, valid, 2);
  refinement.setRadius(0.05F);
  refinement.setMinNeighbours(3);
  refinement.setMaxLatticeRows(4);
  // The disk spans 2 r (f / 2) h / z^2 lattice rows: 1.64 in the top row, 3.89 in the bottom.
  const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  const pcl::index_t far = 10, near = 19 * 20 + 10;
  EXPECT_NEAR(Refinement::diskRows(projection, lattice[far].getVector3fMap(), up, 0.05F), 1.64F,
              0.01F);
  EXPECT_NEAR(Refinement::diskRows(projection, lattice[near].getVector3fMap(), up, 0.05F), 3.89F,
              0.01F);
  pcl::PointCloud<pcl::Normal> normals(20, 20);
  std::vector<std::uint32_t> counts(400, 0);
  pcl::Indices refined;
  refinement.refine(projection, up, lattice, {far, near}, normals, counts, refined);
  EXPECT_EQ(refined, (pcl::Indices{far, near}));
  for (const pcl::index_t i : {far, near}) {
    // The conservative window holds the sphere: the whole image gives the same answer.
    pcl::Normal expected;
    const std::uint32_t count = refinement.sphereAt(2 * (i % 20), 2 * (i / 20), 40, 40, expected);
    EXPECT_EQ(counts[i], (count + 3) / 4) << i;  // the lattice's share, rounded up
    EXPECT_NEAR(normals[i].normal_z, expected.normal_z, 1e-6F) << i;  // lanes in another order
    EXPECT_NEAR(normals[i].curvature, expected.curvature, 1e-6F) << i;
    EXPECT_NEAR(normals[i].normal_z, 1.0F, 1e-4F) << i;  // the floor's
  }
  EXPECT_EQ(counts[0], 0U);  // not asked for

  refinement.setMaxLatticeRows(3);
  refined.clear();
  refinement.refine(projection, up, lattice, {far, near}, normals, counts, refined);
  EXPECT_EQ(refined, (pcl::Indices{far}));
  refinement.setMaxLatticeRows(0);  // off
  refined.clear();
  refinement.refine(projection, up, lattice, {far, near}, normals, counts, refined);
  EXPECT_TRUE(refined.empty());
}

/// Lattice samples 6 cm apart along x (more than r_g = 5 cm), from a full-resolution row at
/// 3 cm; `middle` says what lies between samples 1 and 2. The rows below are a wall 1 m
/// away, no candidates.
pcl::Indices growLatticeRow(bool full_resolution, std::uint8_t middle_valid = 1,
                            float middle_height = 0.0F) {
  Cloud full(6, 4);
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 6; ++u)
      full.at(u, v).getVector3fMap() << 0.5F + 0.03F * static_cast<float>(u), v == 0 ? 0.0F : 1.0F,
          v == 0 ? 0.0F : 0.1F * static_cast<float>(v);
  full.at(3, 0).z = middle_height;
  std::vector<std::uint8_t> valid(full.size(), 1);
  valid[3] = middle_valid;
  auto lattice = pcl::make_shared<Cloud>(3, 2);
  for (int v = 0; v < 2; ++v)
    for (int u = 0; u < 3; ++u) lattice->at(u, v) = full.at(2 * u, 2 * v);
  auto normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>(3, 2);
  for (auto& m : *normals) {
    m.normal_x = m.normal_y = 0.0F;
    m.normal_z = 1.0F;
    m.curvature = 0.0F;
  }
  GreenSegParameters parameters;
  OrganizedSeededRegionGrowing<pcl::PointXYZL> growing;
  growing.setParameters(parameters);
  growing.setInputCloud(lattice);
  growing.setIndices(pcl::make_shared<pcl::Indices>(pcl::Indices{0, 1, 2}));
  growing.setInputNormals(normals);
  growing.setGroundPlane(GroundPlane());
  OrganizedProjection projection;  // looking down from 1 m
  Eigen::Isometry3f down = Eigen::Isometry3f::Identity();
  down.linear() = Eigen::AngleAxisf(3.14159265F, Eigen::Vector3f::UnitX()).toRotationMatrix();
  down.translation() = Eigen::Vector3f(0.5F, 0.0F, 1.0F);
  projection.set(10.0F, 10.0F, 0.0F, 0.0F, down);
  growing.setProjection(projection);
  if (full_resolution) growing.setFullResolution(&full, &valid, 2);
  pcl::PointIndices region;
  growing.segment(region);
  return region.indices;
}

TEST(OrganizedSeededRegionGrowing, LatticeSamplesJoinThroughTheFullResolutionPixels) {
  EXPECT_EQ(growLatticeRow(false), (pcl::Indices{0}));       // 6 cm > r_g: apart on the lattice
  EXPECT_EQ(growLatticeRow(true), (pcl::Indices{0, 1, 2}));  // 3 cm steps at full resolution
  EXPECT_EQ(growLatticeRow(true, 0), (pcl::Indices{0, 1}));  // a pixel out of P_valid
  EXPECT_EQ(growLatticeRow(true, 1, 0.2F), (pcl::Indices{0, 1}));  // above h_ground
}

}  // namespace
}  // namespace pcl_greenseg::test
