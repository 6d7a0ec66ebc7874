// decimation > 1: Eqs. 10-19 on a lattice of every S-th pixel, carried back to every pixel
// by LabelUpsampler (issue 18).

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

#include <gtest/gtest.h>

#include <pcl/common/transforms.h>

#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/features/full_resolution_sphere_refinement.h"
#include "pcl_greenseg/segmentation/label_upsampler.h"
#include "two_box_scene.h"

namespace pcl_greenseg::test {
namespace {

using namespace two_box;  // NOLINT(google-build-using-namespace): the shared scene

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// A 4 x 4 cloud, pixel (u, v) at (u, v, 0) cm: base ground on the plane z = 0.
Cloud gridCloud() {
  Cloud cloud(4, 4);
  for (int v = 0; v < 4; ++v) {
    for (int u = 0; u < 4; ++u) {
      auto& p = cloud.at(u, v);
      p.x = 0.01F * static_cast<float>(u);
      p.y = 0.01F * static_cast<float>(v);
      p.z = 0.0F;
      p.label = 0;
    }
  }
  return cloud;
}

/// 20 cm up: an obstacle by Eq. 6 (h_ground 0.12 < 0.2 <= H_robot 0.5).
void raise(Cloud& cloud, int u, int v) { cloud.at(u, v).z = 0.2F; }

/// The 2 x 2 lattice of gridCloud() labelled A B / C D, sample k with |N| = 10 + k and
/// curvature 0.01 k.
GreenSegResult gridLattice(Label a, Label b, Label c, Label d) {
  GreenSegResult lattice;
  lattice.cloud->resize(4);
  lattice.cloud->width = 2;
  lattice.cloud->height = 2;
  const Label labels[4] = {a, b, c, d};
  lattice.normals->resize(4);
  lattice.rho.resize(4);
  lattice.neighbours.resize(4);
  for (std::size_t k = 0; k < 4; ++k) {
    (*lattice.cloud)[k].label = toValue(labels[k]);
    (*lattice.normals)[k].normal_z = 1.0F;
    (*lattice.normals)[k].curvature = 0.01F * static_cast<float>(k);
    lattice.rho[k] = 1.0F;
    lattice.neighbours[k] = 10 + static_cast<std::uint32_t>(k);
  }
  return lattice;
}

struct Transferred {
  pcl::PointCloud<pcl::Normal> normals;
  std::vector<float> rho;
  std::vector<std::uint32_t> neighbours;
  pcl::Indices obstacles;
  LabelUpsampler<pcl::PointXYZL>::Counts counts;
};

const GroundPlane kFloor;  // z = 0

Transferred transfer(Cloud& cloud, const GreenSegResult& lattice,
                     const std::vector<std::uint8_t>& valid = std::vector<std::uint8_t>(16, 1),
                     const LabelUpsampler<pcl::PointXYZL>::BoundaryTest* boundary = nullptr) {
  LabelUpsampler<pcl::PointXYZL> upsampler;
  upsampler.setDecimation(2);
  if (boundary) upsampler.setBoundaryTest(*boundary);
  LabelUpsampler<pcl::PointXYZL>::BaseTest base;
  base.plane = &kFloor;
  Transferred out;
  out.counts = upsampler.transfer(cloud, valid, base, lattice, out.normals, out.rho, out.neighbours,
                                  out.obstacles);
  return out;
}

Label labelAt(const Cloud& cloud, int u, int v) { return labelFromValue(cloud.at(u, v).label); }

/// What every transfer keeps: |P_ground^RG| is the ground pixels, and Eq. 21's obstacle list
/// every obstacle and every rejected ground pixel (the noise too: on these grids the base
/// stage makes none), in index order.
void expectCountsAndObstacleList(const Cloud& cloud, const Transferred& out) {
  std::size_t ground = 0;
  pcl::Indices expected;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Label label = labelFromValue(cloud[i].label);
    ground += label == Label::kGround ? 1 : 0;
    if (label == Label::kObstacle || label == Label::kNoise)
      expected.push_back(static_cast<pcl::index_t>(i));
  }
  EXPECT_EQ(out.counts.verified, ground);
  EXPECT_EQ(out.obstacles, expected);
}

TEST(LabelUpsampler, EveryBaseGroundPixelTakesItsNearestGroundSample) {
  Cloud cloud = gridCloud();
  cloud.at(1, 0).x = 0.018F;  // nearer to sample B (pixel 2, 0) than to A (0, 0)
  cloud.at(3, 1).y = 0.015F;  // nearer to D (2, 2) than to B (2, 0)
  raise(cloud, 1, 3);         // an obstacle by Eq. 6: kept
  std::vector<std::uint8_t> valid(16, 1);
  valid[2 * 4 + 3] = 0;  // pixel (3, 2): not in P_valid
  const GreenSegResult lattice =
      gridLattice(Label::kGround, Label::kObstacle, Label::kNoise, Label::kGround);
  const Transferred out = transfer(cloud, lattice, valid);

  EXPECT_EQ(out.counts.orphans, 0U);
  EXPECT_EQ(out.counts.base_ground, 14U);
  EXPECT_EQ(labelAt(cloud, 0, 0), Label::kGround);    // A itself
  EXPECT_EQ(labelAt(cloud, 1, 0), Label::kObstacle);  // B, the nearer
  EXPECT_EQ(labelAt(cloud, 2, 0), Label::kObstacle);  // B itself
  EXPECT_EQ(labelAt(cloud, 3, 0), Label::kObstacle);  // beyond the last column: B alone
  EXPECT_EQ(labelAt(cloud, 3, 1), Label::kGround);    // D, the nearer
  EXPECT_EQ(labelAt(cloud, 0, 2), Label::kNoise);     // C itself
  EXPECT_EQ(labelAt(cloud, 0, 1), Label::kGround);    // A and C at 1 cm: the first, A
  EXPECT_EQ(labelAt(cloud, 1, 3), Label::kObstacle);  // its base label
  EXPECT_EQ(labelAt(cloud, 3, 3), Label::kGround);    // D alone
  EXPECT_EQ(labelAt(cloud, 3, 2), Label::kUnknown);   // untouched
  expectCountsAndObstacleList(cloud, out);
  // The sample's surface, |N_i| scaled to every pixel (x 4); nothing off the base ground.
  const std::size_t d = 3 * 4 + 3, off = 3 * 4 + 1;
  EXPECT_FLOAT_EQ(out.normals[d].curvature, 0.03F);
  EXPECT_EQ(out.neighbours[d], 13U * 4U);
  EXPECT_FLOAT_EQ(out.rho[d], 1.0F);
  EXPECT_TRUE(std::isnan(out.normals[off].normal_x));
  EXPECT_TRUE(std::isnan(out.rho[off]));
  EXPECT_EQ(out.neighbours[off], 0U);
  EXPECT_EQ(out.normals.width, 4U);
  EXPECT_EQ(out.normals.height, 4U);
}

/// gridCloud() tilted 35 degrees about the y axis (z = 0.7 x): still base ground (at most
/// 2.1 cm up), but a surface that Eq. 14 rejects (rho = 0.82 < rho_min = 0.9).
Cloud tiltedGrid() {
  Cloud cloud = gridCloud();
  for (auto& p : cloud) p.z = 0.7F * p.x;
  return cloud;
}

/// Every pixel's own sphere on `cloud` (r = 5 cm, at least `min_neighbours`): a camera 10 cm
/// above the grid, looking down, whose windows hold the whole 4 x 4 image.
LabelUpsampler<pcl::PointXYZL>::BoundaryTest boundaryTestOn(
    FullResolutionSphereRefinement<pcl::PointXYZL>& sphere, const Cloud& cloud,
    const std::vector<std::uint8_t>& valid, int min_neighbours = 3) {
  sphere.setFullResolution(cloud, valid, 2);
  sphere.setRadius(0.05F);
  sphere.setMinNeighbours(min_neighbours);
  Eigen::Isometry3f down = Eigen::Isometry3f::Identity();
  down.linear() = Eigen::AngleAxisf(3.14159265F, Eigen::Vector3f::UnitX()).toRotationMatrix();
  down.translation() = Eigen::Vector3f(0.015F, 0.015F, 0.1F);
  LabelUpsampler<pcl::PointXYZL>::BoundaryTest test;
  test.sphere = &sphere;
  test.projection.set(100.0F, 100.0F, 1.5F, 1.5F, down);
  return test;
}

TEST(LabelUpsampler, APixelBesideASampleThatIsNotGroundDecidesOnItsOwnSphere) {
  // A ground, B rejected ground, C and D ground; the surface is tilted, so every pixel's
  // own sphere rejects it. Tested: the pixels that would take a ground sample while one of
  // the 2 x 2 samples from their lattice pixel is not ground.
  const std::vector<std::uint8_t> valid(16, 1);
  const GreenSegResult lattice =
      gridLattice(Label::kGround, Label::kObstacle, Label::kGround, Label::kGround);
  Cloud plain = tiltedGrid();
  transfer(plain, lattice);                         // without the test: the nearest sample
  EXPECT_EQ(labelAt(plain, 1, 0), Label::kGround);  // A and B at 1 cm: the first, A

  Cloud cloud = tiltedGrid();
  FullResolutionSphereRefinement<pcl::PointXYZL> sphere;
  const auto test = boundaryTestOn(sphere, cloud, valid);
  const Transferred out = transfer(cloud, lattice, valid, &test);
  // (1, 0) and (0, 1), (1, 1) see B among the samples from lattice pixel (0, 0): rejected
  // ground with a surface and kappa ~ 0, obstacles (Eq. 20).
  EXPECT_EQ(labelAt(cloud, 1, 0), Label::kObstacle);
  EXPECT_EQ(labelAt(cloud, 0, 1), Label::kObstacle);
  EXPECT_EQ(labelAt(cloud, 1, 1), Label::kObstacle);
  EXPECT_EQ(labelAt(cloud, 0, 0), Label::kGround);  // a sample keeps its own label
  EXPECT_EQ(labelAt(cloud, 2, 2), Label::kGround);
  // From lattice pixel (1, 1) only D is in reach: not tested, D's label.
  EXPECT_EQ(labelAt(cloud, 3, 3), Label::kGround);
  EXPECT_EQ(labelAt(cloud, 0, 3), Label::kGround);  // C and D, both ground
  EXPECT_EQ(out.counts.boundary_tested, 3U);
  EXPECT_EQ(out.counts.boundary_rejected, 3U);
  // A tested pixel carries its own surface: rho of the 35 degree tilt.
  const std::size_t tested = 0 * 4 + 1;
  EXPECT_NEAR(out.rho[tested], std::cos(std::atan(0.7F)), 1e-4F);
  EXPECT_EQ(out.neighbours[tested], 16U);  // the whole grid, |N_i| of its own sphere
  EXPECT_TRUE(std::find(out.obstacles.begin(), out.obstacles.end(),
                        static_cast<pcl::index_t>(tested)) != out.obstacles.end());

  // Too few neighbours in its own sphere: noise (Sec. 3.2.1).
  Cloud sparse = tiltedGrid();
  FullResolutionSphereRefinement<pcl::PointXYZL> strict;
  const auto strict_test = boundaryTestOn(strict, sparse, valid, 17);
  transfer(sparse, lattice, valid, &strict_test);
  EXPECT_EQ(labelAt(sparse, 1, 0), Label::kNoise);

  // A flat grid passes its own spheres: the pixels stay ground.
  Cloud flat = gridCloud();
  FullResolutionSphereRefinement<pcl::PointXYZL> flat_sphere;
  const auto flat_test = boundaryTestOn(flat_sphere, flat, valid);
  const Transferred flat_out = transfer(flat, lattice, valid, &flat_test);
  EXPECT_EQ(labelAt(flat, 1, 0), Label::kGround);
  EXPECT_EQ(flat_out.counts.boundary_tested, 3U);
  EXPECT_EQ(flat_out.counts.boundary_rejected, 0U);
}

TEST(LabelUpsampler, ASampleThatIsNotGroundTestsOnlyThePixelsWithinReach) {
  // The scene above: B, rejected ground, is pixel (2, 0) at (2, 0, 1.4) cm. Within 2 cm of
  // it: (1, 0) at 1.2 cm and (1, 1) at 1.6 cm, which decide on their own spheres; (0, 1),
  // 2.6 cm away, takes A's label as without the test.
  const std::vector<std::uint8_t> valid(16, 1);
  const GreenSegResult lattice =
      gridLattice(Label::kGround, Label::kObstacle, Label::kGround, Label::kGround);
  Cloud cloud = tiltedGrid();
  FullResolutionSphereRefinement<pcl::PointXYZL> sphere;
  auto test = boundaryTestOn(sphere, cloud, valid);
  test.reach = 0.02F;
  const Transferred out = transfer(cloud, lattice, valid, &test);
  EXPECT_EQ(labelAt(cloud, 1, 0), Label::kObstacle);
  EXPECT_EQ(labelAt(cloud, 1, 1), Label::kObstacle);
  EXPECT_EQ(labelAt(cloud, 0, 1), Label::kGround);
  EXPECT_EQ(out.counts.boundary_tested, 2U);

  // Nothing within 1 cm of B: no pixel is tested, the labels are the nearest samples'.
  Cloud near = tiltedGrid();
  FullResolutionSphereRefinement<pcl::PointXYZL> near_sphere;
  auto near_test = boundaryTestOn(near_sphere, near, valid);
  near_test.reach = 0.01F;
  const Transferred near_out = transfer(near, lattice, valid, &near_test);
  EXPECT_EQ(near_out.counts.boundary_tested, 0U);
  Cloud plain = tiltedGrid();
  transfer(plain, lattice);
  for (std::size_t i = 0; i < plain.size(); ++i) EXPECT_EQ(near[i].label, plain[i].label) << i;
}

TEST(LabelUpsampler, TheRingTestsTheGroundBesideRejectedGroundOnce) {
  // The reach scene: rejected ground after the transfer is B (2, 0), the pixels that take
  // B's label, (3, 0), (2, 1) and (3, 1), and the two the boundary test rejects, (1, 0) and
  // (1, 1). The ring: the ground pixels beside those that are no sample and were not
  // tested, (0, 1), (1, 2) and (3, 2); all reject on the tilted grid. A and D, samples
  // beside them, keep their own labels. Row 3 lies beside (1, 2) and (3, 2) only, which the
  // ring rejected: it makes no further ring, and row 3 stays ground.
  const std::vector<std::uint8_t> valid(16, 1);
  const GreenSegResult lattice =
      gridLattice(Label::kGround, Label::kObstacle, Label::kGround, Label::kGround);
  Cloud cloud = tiltedGrid();
  FullResolutionSphereRefinement<pcl::PointXYZL> sphere;
  auto test = boundaryTestOn(sphere, cloud, valid);
  test.reach = 0.02F;
  test.ring = true;
  const Transferred out = transfer(cloud, lattice, valid, &test);
  for (const auto& [u, v] : {std::pair{0, 1}, {1, 2}, {3, 2}, {1, 0}, {1, 1}})
    EXPECT_EQ(labelAt(cloud, u, v), Label::kObstacle) << u << ", " << v;
  for (const auto& [u, v] : {std::pair{0, 0}, {2, 2}, {0, 2}, {0, 3}, {1, 3}, {2, 3}, {3, 3}})
    EXPECT_EQ(labelAt(cloud, u, v), Label::kGround) << u << ", " << v;
  EXPECT_EQ(out.counts.boundary_tested, 2U + 3U);
  EXPECT_EQ(out.counts.boundary_rejected, 2U + 3U);
  expectCountsAndObstacleList(cloud, out);  // the ring's rejections merged in
  // A ring pixel carries its own surface, as a tested one does.
  EXPECT_NEAR(out.rho[1 * 4 + 0], std::cos(std::atan(0.7F)), 1e-4F);
  EXPECT_EQ(out.neighbours[1 * 4 + 0], 16U);

  // A flat grid: (1, 0) and (1, 1) pass, so only (1, 2) and (3, 2) lie beside rejected
  // ground (B's pixels); all four tested stay ground, and (0, 1) is not tested.
  Cloud flat = gridCloud();
  FullResolutionSphereRefinement<pcl::PointXYZL> flat_sphere;
  auto flat_test = boundaryTestOn(flat_sphere, flat, valid);
  flat_test.reach = 0.02F;
  flat_test.ring = true;
  const Transferred flat_out = transfer(flat, lattice, valid, &flat_test);
  EXPECT_EQ(flat_out.counts.boundary_tested, 2U + 2U);
  EXPECT_EQ(flat_out.counts.boundary_rejected, 0U);
  EXPECT_EQ(labelAt(flat, 0, 1), Label::kGround);
}

TEST(LabelUpsampler, ASampleOffTheBaseGroundIsNeverTaken) {
  // B's own pixel is an obstacle by Eq. 6, so whatever the lattice called B does not count:
  // its neighbours take A or D.
  Cloud cloud = gridCloud();
  raise(cloud, 2, 0);
  const GreenSegResult lattice =
      gridLattice(Label::kGround, Label::kNoise, Label::kGround, Label::kGround);
  transfer(cloud, lattice);
  EXPECT_EQ(labelAt(cloud, 2, 0), Label::kObstacle);
  EXPECT_EQ(labelAt(cloud, 1, 0), Label::kGround);
  EXPECT_EQ(labelAt(cloud, 3, 0), Label::kGround);  // the wider square: D
}

TEST(LabelUpsampler, GroundWithNoGroundSampleAroundIsAnObstacle) {
  Cloud cloud = gridCloud();
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 4; ++u)
      if (u != 1 || v != 1) raise(cloud, u, v);
  const GreenSegResult lattice =
      gridLattice(Label::kGround, Label::kGround, Label::kGround, Label::kGround);
  const Transferred out = transfer(cloud, lattice);
  EXPECT_EQ(out.counts.orphans, 1U);
  EXPECT_EQ(out.counts.verified, 0U);
  EXPECT_EQ(labelAt(cloud, 1, 1), Label::kObstacle);
  EXPECT_TRUE(std::isnan(out.normals[1 * 4 + 1].curvature));
  EXPECT_EQ(out.obstacles.size(), 16U);
}

TEST(LabelUpsampler, RefusesALatticeOfAnotherSize) {
  Cloud cloud = gridCloud();
  GreenSegResult lattice =
      gridLattice(Label::kGround, Label::kGround, Label::kGround, Label::kGround);
  lattice.cloud->width = 4;
  lattice.cloud->height = 1;
  EXPECT_THROW(transfer(cloud, lattice), std::invalid_argument);
  lattice.cloud->width = 2;
  lattice.cloud->height = 2;
  EXPECT_THROW(transfer(cloud, lattice, std::vector<std::uint8_t>(15, 1)), std::invalid_argument);
  EXPECT_EQ(LabelUpsampler<pcl::PointXYZL>::latticeSize(641, 2), 321U);
  EXPECT_EQ(LabelUpsampler<pcl::PointXYZL>::latticeSize(480, 3), 160U);
}

GreenSegParameters decimated(SearchMethod search, int decimation) {
  GreenSegParameters parameters;
  parameters.search = search;
  parameters.decimation = decimation;
  return parameters;
}

TEST(DecimatedPipeline, AgreesWithTheExactOrganizedPath) {
  for (const float noise : {0.0F, 0.002F}) {
    const Cloud camera = renderBoxes(noise);
    const GreenSegResult exact = runPipeline(camera, SearchMethod::kOrganized);
    for (const SearchMethod search : {SearchMethod::kBox, SearchMethod::kOrganized}) {
      const GreenSegResult fast = runPipeline(camera, decimated(search, 2));
      EXPECT_EQ(fast.search, toString(search));
      EXPECT_EQ(fast.cloud->width, static_cast<std::uint32_t>(kWidth));
      EXPECT_EQ(fast.cloud->height, static_cast<std::uint32_t>(kHeight));
      EXPECT_EQ(fast.normals->size(), fast.cloud->size());
      const Agreement agreement = agreementOf(fast, exact);  // also: the same valid points
      ASSERT_GT(agreement.valid, 40000U);
      // A 160 x 120 lattice of this 320 x 240 image: the far floor's spheres (r = 5 cm is
      // 5 pixels at 3 m) hold a quarter of the samples, and 2 mm of noise costs 2.5 %.
      EXPECT_GE(agreement.same, 0.97) << "noise " << noise << ' ' << toString(search);
      EXPECT_GE(agreement.ground_iou, 0.97) << "noise " << noise << ' ' << toString(search);
      EXPECT_EQ(fast.base_ground_points, exact.base_ground_points);  // Eq. 6 on every pixel
    }
  }
}

TEST(DecimatedPipeline, TheBoundaryTestOnlyRejectsGroundAndComesCloserToTheExactPath) {
  for (const float noise : {0.0F, 0.002F}) {
    const Cloud camera = renderBoxes(noise);
    const GreenSegResult exact = runPipeline(camera, SearchMethod::kOrganized);
    GreenSegParameters parameters = decimated(SearchMethod::kBox, 2);
    const GreenSegResult plain = runPipeline(camera, parameters);
    parameters.decimation_boundary = 1;
    const GreenSegResult tested = runPipeline(camera, parameters);
    std::size_t turned = 0;
    for (std::size_t i = 0; i < plain.cloud->size(); ++i) {
      const Label before = labelFromValue((*plain.cloud)[i].label);
      const Label after = labelFromValue((*tested.cloud)[i].label);
      if (before == after) continue;
      ++turned;
      EXPECT_EQ(before, Label::kGround) << i;  // only ground is put in question
      EXPECT_TRUE(after == Label::kObstacle || after == Label::kNoise) << i;
      EXPECT_NE(i % kWidth % 2 == 0 && i / kWidth % 2 == 0, true) << i;  // never a sample
    }
    EXPECT_GT(turned, 0U) << "noise " << noise;  // the boxes' feet
    EXPECT_GE(agreementOf(tested, exact).same, agreementOf(plain, exact).same) << noise;
  }
}

TEST(DecimatedPipeline, TheRingOnlyRejectsGroundBesideRejectedGround) {
  // decimation_boundary 2 is 1 and then the ring: every label it changes was ground, is
  // no sample, and lies beside a pixel that the run without the ring does not call ground.
  for (const float noise : {0.0F, 0.002F}) {
    const Cloud camera = renderBoxes(noise);
    const GreenSegResult exact = runPipeline(camera, SearchMethod::kOrganized);
    GreenSegParameters parameters = decimated(SearchMethod::kBox, 2);
    parameters.decimation_boundary = 1;
    const GreenSegResult tested = runPipeline(camera, parameters);
    parameters.decimation_boundary = 2;
    const GreenSegResult ring = runPipeline(camera, parameters);
    const auto labelOf = [](const GreenSegResult& r, int u, int v) {
      return labelFromValue((*r.cloud)[static_cast<std::size_t>(v) * kWidth + u].label);
    };
    std::size_t turned = 0;
    for (int v = 0; v < static_cast<int>(kHeight); ++v)
      for (int u = 0; u < static_cast<int>(kWidth); ++u) {
        const Label before = labelOf(tested, u, v), after = labelOf(ring, u, v);
        if (before == after) continue;
        ++turned;
        EXPECT_EQ(before, Label::kGround) << u << ", " << v;
        EXPECT_TRUE(after == Label::kObstacle || after == Label::kNoise) << u << ", " << v;
        EXPECT_FALSE(u % 2 == 0 && v % 2 == 0) << u << ", " << v;  // never a sample
        bool beside = false;
        for (int y = std::max(v - 1, 0); y <= std::min(v + 1, static_cast<int>(kHeight) - 1); ++y)
          for (int x = std::max(u - 1, 0); x <= std::min(u + 1, static_cast<int>(kWidth) - 1);
               ++x) {
            const Label l = labelOf(tested, x, y);
            beside = beside || (l != Label::kGround && l != Label::kUnknown);
          }
        EXPECT_TRUE(beside) << u << ", " << v;
      }
    EXPECT_GT(turned, 0U) << "noise " << noise;
    EXPECT_GE(agreementOf(ring, exact).same, agreementOf(tested, exact).same) << noise;
    // Eq. 21's obstacle cloud keeps index order and every obstacle, the ring's included.
    std::size_t obstacles = 0, listed = 0;
    for (const auto& p : *ring.cloud) obstacles += labelFromValue(p.label) == Label::kObstacle;
    for (std::size_t k = 0; k < ring.obstacle_indices.size(); ++k) {
      if (k > 0) {
        EXPECT_LT(ring.obstacle_indices[k - 1], ring.obstacle_indices[k]);
      }
      listed += labelFromValue((*ring.cloud)[ring.obstacle_indices[k]].label) == Label::kObstacle;
    }
    EXPECT_EQ(listed, obstacles);
    EXPECT_EQ(ring.region_points, ring.label_counts[toValue(Label::kGround)]);
  }
}

TEST(RealTimeParameters, SetTheRealTimePathAndKeepTheProfile) {
  const GreenSegParameters field = profileParameters(Profile::kField);
  const GreenSegParameters p = realTimeParameters(field);
  EXPECT_EQ(p.search, SearchMethod::kBox);
  EXPECT_EQ(p.decimation, 2);
  EXPECT_EQ(p.decimation_boundary, 2);
  EXPECT_EQ(p.box_reject_passes, 2);
  EXPECT_EQ(p.box_passes, field.box_passes);
  EXPECT_EQ(p.max_step, field.max_step);  // the profile's own choices stay
  EXPECT_EQ(p.halo_tolerance, field.halo_tolerance);
  EXPECT_EQ(p.min_component_points, field.min_component_points);
  EXPECT_EQ(p.r_neighbors, field.r_neighbors);
  EXPECT_EQ(validate(p), "");
}

TEST(DecimatedPipeline, TheRealTimePathAgreesWithTheExactOrganizedPath) {
  for (const float noise : {0.0F, 0.002F}) {
    const Cloud camera = renderBoxes(noise);
    const GreenSegResult exact = runPipeline(camera, SearchMethod::kOrganized);
    const GreenSegResult fast = runPipeline(camera, realTimeParameters(GreenSegParameters()));
    EXPECT_EQ(fast.search, "box");
    const Agreement agreement = agreementOf(fast, exact);
    ASSERT_GT(agreement.valid, 40000U);
    // As the decimated box path above; its boundary test decides the boxes' feet on their
    // own spheres.
    EXPECT_GE(agreement.same, 0.97) << "noise " << noise;
    EXPECT_GE(agreement.ground_iou, 0.97) << "noise " << noise;
    EXPECT_EQ(fast.base_ground_points, exact.base_ground_points);
  }
}

TEST(DecimatedPipeline, TheWallsAreNeverGround) {
  const GreenSegResult fast = runPipeline(renderBoxes(0.0F), decimated(SearchMethod::kBox, 2));
  std::size_t walls = 0;
  for (const pcl::PointXYZL& p : *fast.cloud) {
    if (labelFromValue(p.label) == Label::kUnknown || !(onTallBox(p) || onLowBox(p))) continue;
    if (p.z < 0.03F) continue;  // the feet, as on the box path
    ++walls;
    EXPECT_NE(labelFromValue(p.label), Label::kGround) << p.x << ' ' << p.y << ' ' << p.z;
  }
  EXPECT_GT(walls, 1000U);
}

TEST(DecimatedPipeline, TheResultDescribesEveryPixel) {
  const Cloud camera = renderBoxes(0.002F);
  const GreenSegResult fast = runPipeline(camera, decimated(SearchMethod::kBox, 2));
  std::size_t ground = 0, obstacles = 0;
  for (std::size_t i = 0; i < fast.cloud->size(); ++i) {
    const Label label = labelFromValue((*fast.cloud)[i].label);
    EXPECT_EQ(label == Label::kUnknown, !std::isfinite(camera[i].z)) << i;
    ground += label == Label::kGround ? 1 : 0;
    obstacles += label == Label::kObstacle ? 1 : 0;
    if (label != Label::kGround) continue;
    EXPECT_TRUE(std::isfinite((*fast.normals)[i].curvature)) << i;
    EXPECT_GE(fast.neighbours[i], 30U) << i;  // n_neighbors, counted on every pixel
  }
  EXPECT_EQ(fast.region_points, ground);
  EXPECT_EQ(fast.label_counts[toValue(Label::kGround)], ground);
  // Eq. 21's obstacle cloud, in index order: every obstacle, and beside them only noise
  // (rejected ground that became noise; the base stage's noise is not in it).
  std::size_t listed_obstacles = 0;
  for (std::size_t k = 0; k < fast.obstacle_indices.size(); ++k) {
    const auto i = fast.obstacle_indices[k];
    if (k > 0) {
      EXPECT_LT(fast.obstacle_indices[k - 1], i);
    }
    const Label label = labelFromValue((*fast.cloud)[i].label);
    EXPECT_TRUE(label == Label::kObstacle || label == Label::kNoise) << i;
    listed_obstacles += label == Label::kObstacle ? 1 : 0;
  }
  EXPECT_EQ(listed_obstacles, obstacles);
  ASSERT_GE(fast.seed, 0);
  EXPECT_EQ(labelFromValue((*fast.cloud)[fast.seed].label), Label::kGround);
  // One timing per stage; they add up to the total.
  double sum = 0.0;
  bool decimation = false, upsampling = false;
  for (const auto& timing : fast.timings) {
    sum += timing.ms;
    decimation |= timing.stage == "decimation";
    upsampling |= timing.stage == "upsampling";
    for (const auto& other : fast.timings) {
      if (&other == &timing) continue;
      EXPECT_NE(other.stage, timing.stage);
    }
  }
  EXPECT_TRUE(decimation && upsampling);
  EXPECT_NEAR(sum, fast.total_ms, 1e-9);
}

TEST(DecimatedPipeline, SameLabelsRunAfterRunAndOnAFreshPipeline) {
  const Cloud camera = renderBoxes(0.002F);
  GreenSegPipeline pipeline(decimated(SearchMethod::kBox, 2));
  pipeline.setExtrinsics(kMount);
  GreenSegResult first, second;
  pipeline.compute(camera, first);
  pipeline.compute(camera, second);
  const GreenSegResult fresh = runPipeline(camera, decimated(SearchMethod::kBox, 2));
  for (std::size_t i = 0; i < first.cloud->size(); ++i) {
    ASSERT_EQ((*first.cloud)[i].label, (*second.cloud)[i].label) << i;
    ASSERT_EQ((*first.cloud)[i].label, (*fresh.cloud)[i].label) << i;
  }
  EXPECT_EQ(0, std::memcmp(first.rho.data(), fresh.rho.data(), first.rho.size() * sizeof(float)));
}

TEST(DecimatedPipeline, OddSizesAndStridesOfThreeRun) {
  // A 319 x 239 crop has a partial last lattice column and row.
  const Cloud full = renderBoxes(0.002F);
  Cloud crop(319, 239);
  for (int v = 0; v < 239; ++v)
    for (int u = 0; u < 319; ++u) crop.at(u, v) = full.at(u, v);
  const GreenSegResult exact = runPipeline(crop, SearchMethod::kOrganized);
  for (const int s : {2, 3}) {
    const GreenSegResult fast = runPipeline(crop, decimated(SearchMethod::kBox, s));
    EXPECT_EQ(fast.cloud->width, 319U);
    EXPECT_EQ(fast.cloud->height, 239U);
    const Agreement agreement = agreementOf(fast, exact);
    // S = 3 leaves a far sphere of this small image a handful of samples (89 % agree).
    EXPECT_GE(agreement.same, s == 2 ? 0.97 : 0.85) << s;
  }
}

TEST(DecimatedPipeline, AnUnorganizedCloudIgnoresIt) {
  // No pixel grid, no lattice: the voxel path on every point, as without decimation.
  Cloud camera = renderBoxes(0.0F);
  camera.width = static_cast<std::uint32_t>(camera.size());
  camera.height = 1;
  GreenSegParameters parameters = decimated(SearchMethod::kAuto, 2);
  const GreenSegResult fast = runPipeline(camera, parameters);
  parameters.decimation = 1;
  const GreenSegResult plain = runPipeline(camera, parameters);
  EXPECT_EQ(fast.search, "voxel");
  for (std::size_t i = 0; i < fast.cloud->size(); ++i)
    ASSERT_EQ((*fast.cloud)[i].label, (*plain.cloud)[i].label) << i;
}

}  // namespace
}  // namespace pcl_greenseg::test
