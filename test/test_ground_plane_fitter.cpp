#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "pcl_greenseg/segmentation/ground_plane_fitter.h"
#include "synthetic_scenes.h"

namespace pcl_greenseg::test {
namespace {

constexpr float kStep = 0.012F;  // keeps grid distances off r = r_g = 0.05 exactly

GreenSegParameters parametersFor(PlaneMethod method) {
  GreenSegParameters p;
  p.plane_method = method;
  return p;
}

class GroundPlaneFitterTest : public ::testing::TestWithParam<PlaneMethod> {};

TEST_P(GroundPlaneFitterTest, RecoversATiltedPlaneExactly) {
  auto cloud = pcl::make_shared<Cloud>();
  const float slope = std::tan(10.0F * static_cast<float>(M_PI) / 180.0F);
  addFloor(*cloud, 0.5F, 2.0F, -0.5F, 0.5F, kStep, 0.05F, slope);
  finishUnorganized(*cloud);
  GroundPlaneFitter<pcl::PointXYZL> fitter;
  fitter.setParameters(parametersFor(GetParam()));
  fitter.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  ASSERT_TRUE(fitter.segment(inliers, coefficients));
  ASSERT_EQ(coefficients.values.size(), 4U);
  // z = 0.05 + slope (x - 0.5)  <=>  -slope x + z + (0.5 slope - 0.05) = 0
  const Eigen::Vector3f expected = Eigen::Vector3f(-slope, 0.0F, 1.0F).normalized();
  EXPECT_NEAR(coefficients.values[0], expected.x(), 1e-5);
  EXPECT_NEAR(coefficients.values[1], expected.y(), 1e-5);
  EXPECT_NEAR(coefficients.values[2], expected.z(), 1e-5);
  EXPECT_NEAR(coefficients.values[3], (0.5F * slope - 0.05F) * expected.z(), 1e-5);
  EXPECT_NEAR(fitter.getPlane().inclineDegrees(), 10.0, 1e-3);
  EXPECT_EQ(inliers.indices.size(), cloud->size());
}

TEST_P(GroundPlaneFitterTest, LabelsEq6OnFloorBoxAndBeam) {
  auto cloud = pcl::make_shared<Cloud>();
  addFloor(*cloud, 0.5F, 2.0F, -0.5F, 0.5F, kStep);
  const std::size_t floor_end = cloud->size();
  addBox(*cloud, 1.0F, 1.2F, -0.1F, 0.1F, 0.3F, kStep);
  const std::size_t box_end = cloud->size();
  cloud->push_back(point(1.5F, 0.0F, 0.8F));   // beam above the robot
  cloud->push_back(point(1.5F, 0.2F, -0.3F));  // multipath ghost below the floor
  cloud->push_back(nanPoint());
  finishUnorganized(*cloud);

  GroundPlaneFitter<pcl::PointXYZL> fitter;
  fitter.setParameters(parametersFor(GetParam()));
  fitter.setInputCloud(cloud);
  Cloud labelled;
  fitter.label(labelled);
  ASSERT_EQ(labelled.size(), cloud->size());
  ASSERT_TRUE(fitter.planeFound());
  EXPECT_NEAR(fitter.getPlane().normal.z(), 1.0F, 1e-4);
  // The box walls' lowest rows sit inside the band and pull Eq. 7 up by several millimetres.
  EXPECT_NEAR(fitter.getPlane().d, 0.0F, 1e-2);
  for (std::size_t i = 0; i < floor_end; ++i) {
    ASSERT_EQ(labelled[i].label, toValue(Label::kGround));
  }
  for (std::size_t i = floor_end; i < box_end; ++i) {
    const float delta = fitter.getPlane().signedDistance(labelled[i].getVector3fMap());
    const Label expected = delta <= 0.12F ? Label::kGround : Label::kObstacle;
    ASSERT_EQ(labelled[i].label, toValue(expected)) << "box point z = " << labelled[i].z;
  }
  EXPECT_EQ(labelled[box_end].label, toValue(Label::kAbove));
  EXPECT_EQ(labelled[box_end + 1].label, toValue(Label::kNoise));
  EXPECT_EQ(labelled[box_end + 2].label, toValue(Label::kUnknown));
}

TEST_P(GroundPlaneFitterTest, RampInsideMaxInclineIsGround) {
  auto cloud = pcl::make_shared<Cloud>();
  addFloor(*cloud, 0.5F, 2.0F, -0.5F, 0.5F, kStep, 0.0F,
           std::tan(25.0F * static_cast<float>(M_PI) / 180.0F));
  finishUnorganized(*cloud);
  GroundPlaneFitter<pcl::PointXYZL> fitter;
  fitter.setParameters(parametersFor(GetParam()));
  fitter.setInputCloud(cloud);
  Cloud labelled;
  fitter.label(labelled);
  ASSERT_TRUE(fitter.planeFound());
  for (const auto& p : labelled) {
    ASSERT_EQ(p.label, toValue(Label::kGround));
  }
}

TEST_P(GroundPlaneFitterTest, RampBeyondMaxInclineGivesNoGround) {
  auto cloud = pcl::make_shared<Cloud>();
  addFloor(*cloud, 0.5F, 1.5F, -0.5F, 0.5F, kStep, 0.0F,
           std::tan(40.0F * static_cast<float>(M_PI) / 180.0F));
  finishUnorganized(*cloud);
  GroundPlaneFitter<pcl::PointXYZL> fitter;
  fitter.setParameters(parametersFor(GetParam()));
  fitter.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  EXPECT_FALSE(fitter.segment(inliers, coefficients));
  EXPECT_TRUE(inliers.indices.empty());
  EXPECT_TRUE(coefficients.values.empty());
  Cloud labelled;
  fitter.label(labelled);
  for (const auto& p : labelled) {
    ASSERT_NE(p.label, toValue(Label::kGround));
  }
}

TEST_P(GroundPlaneFitterTest, DeterministicAndIndexRespecting) {
  auto cloud = pcl::make_shared<Cloud>();
  addFloor(*cloud, 0.5F, 2.0F, -0.5F, 0.5F, kStep);
  addScatter(*cloud, 3000, 0.5F, 2.0F, -0.5F, 0.5F, -0.2F, 0.6F);
  finishUnorganized(*cloud);
  auto indices = pcl::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < cloud->size(); i += 2) indices->push_back(static_cast<int>(i));
  Cloud first, second;
  for (Cloud* out : {&first, &second}) {
    GroundPlaneFitter<pcl::PointXYZL> fitter;
    fitter.setParameters(parametersFor(GetParam()));
    fitter.setInputCloud(cloud);
    fitter.setIndices(indices);
    fitter.label(*out);
  }
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    ASSERT_EQ(first[i].label, second[i].label);
    if (i % 2 == 1) {
      ASSERT_EQ(first[i].label, toValue(Label::kUnknown));
    }  // not indexed
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, GroundPlaneFitterTest,
                         ::testing::Values(PlaneMethod::kRansac, PlaneMethod::kGpf),
                         [](const auto& info) { return toString(info.param); });

// Why RANSAC is the default: multipath ghosts below the floor (the greenhouse artefact the
// paper is about) are the "lowest points" that Ground Plane Fitting seeds from.
TEST(GroundPlaneFitter, RansacIgnoresGhostsThatCaptureGpf) {
  auto cloud = pcl::make_shared<Cloud>();
  addFloor(*cloud, 0.5F, 2.0F, -0.5F, 0.5F, kStep);
  const std::size_t floor_points = cloud->size();
  addScatter(*cloud, 300, 0.6F, 1.9F, -0.4F, 0.4F, -0.6F, -0.3F, 99U);  // 2.8 % of the points
  finishUnorganized(*cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  GroundPlaneFitter<pcl::PointXYZL> ransac;
  ransac.setParameters(parametersFor(PlaneMethod::kRansac));
  ransac.setInputCloud(cloud);
  ASSERT_TRUE(ransac.segment(inliers, coefficients));
  EXPECT_NEAR(ransac.getPlane().d, 0.0F, 1e-4);
  EXPECT_EQ(inliers.indices.size(), floor_points);

  GroundPlaneFitter<pcl::PointXYZL> gpf;
  gpf.setParameters(parametersFor(PlaneMethod::kGpf));
  gpf.setInputCloud(cloud);
  gpf.segment(inliers, coefficients);
  EXPECT_LT(inliers.indices.size(), floor_points / 10);  // GPF settles among the ghosts
}

// The adaptive stop (ransac_confidence): a floor alone ends the search within a few
// hypotheses; a floor of 40 % of the points needs log(1 - p) / log(1 - 0.4^3) = 105 of them
// at least, and the refined plane and ground set are those of all 500.
TEST(GroundPlaneFitter, RansacStopsOnceAnAllGroundSampleIsLikely) {
  const auto fit = [](const Cloud::Ptr& cloud, double confidence, pcl::PointIndices& inliers,
                      int& hypotheses) {
    GreenSegParameters p = parametersFor(PlaneMethod::kRansac);
    p.ransac_confidence = confidence;
    GroundPlaneFitter<pcl::PointXYZL> fitter;
    fitter.setParameters(p);
    fitter.setInputCloud(cloud);
    pcl::ModelCoefficients coefficients;
    EXPECT_TRUE(fitter.segment(inliers, coefficients));
    hypotheses = fitter.getRansacHypotheses();
    return fitter.getPlane();
  };
  auto floor_only = pcl::make_shared<Cloud>();
  addFloor(*floor_only, 0.5F, 2.0F, -0.5F, 0.5F, kStep);
  finishUnorganized(*floor_only);
  pcl::PointIndices inliers;
  int hypotheses = 0;
  fit(floor_only, 0.999, inliers, hypotheses);
  EXPECT_GE(hypotheses, 1);
  EXPECT_LE(hypotheses, 3);
  EXPECT_EQ(inliers.indices.size(), floor_only->size());

  auto cluttered = pcl::make_shared<Cloud>();
  addFloor(*cluttered, 0.5F, 2.0F, -0.5F, 0.5F, kStep);
  const std::size_t floor_points = cluttered->size();
  const int clutter = static_cast<int>(floor_points * 3 / 2);  // the floor is 40 %
  addScatter(*cluttered, clutter, 0.6F, 1.9F, -0.4F, 0.4F, 0.3F, 1.2F, 7U);
  finishUnorganized(*cluttered);
  const double w = static_cast<double>(floor_points) / static_cast<double>(cluttered->size());
  const double fewest = std::log(1.0 - 0.999) / std::log(1.0 - w * w * w);
  pcl::PointIndices adaptive_inliers, fixed_inliers;
  int adaptive = 0, fixed = 0;
  const GroundPlane adaptive_plane = fit(cluttered, 0.999, adaptive_inliers, adaptive);
  const GroundPlane fixed_plane = fit(cluttered, 1.0, fixed_inliers, fixed);
  EXPECT_EQ(fixed, 500);
  EXPECT_GE(adaptive, static_cast<int>(std::floor(fewest)));
  EXPECT_LT(adaptive, 500);
  EXPECT_EQ(adaptive_inliers.indices.size(), floor_points);
  EXPECT_EQ(adaptive_inliers.indices, fixed_inliers.indices);
  EXPECT_NEAR(adaptive_plane.d, fixed_plane.d, 1e-6);
  EXPECT_NEAR(adaptive_plane.normal.z(), fixed_plane.normal.z(), 1e-6);
}

// RANSAC's early stop must not change the winner: the count is exact whenever it beats the
// bar, and never above the bar otherwise, wherever the inliers sit in the arrays.
TEST(CountInliersAbove, ExactWhenItBeatsTheBarAndNeverOverItOtherwise) {
  GroundPlane plane;
  plane.normal = Eigen::Vector3f(0.1F, -0.2F, 1.0F).normalized();
  plane.d = -0.05F;
  std::mt19937 rng(7U);
  std::uniform_real_distribution<float> coordinate(-2.0F, 2.0F), height(-0.5F, 0.5F);
  for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{2047}, std::size_t{2048},
                              std::size_t{9000}, std::size_t{9001}}) {
    std::vector<float> xs(n), ys(n), zs(n);
    for (std::size_t k = 0; k < n; ++k) xs[k] = coordinate(rng), ys[k] = coordinate(rng);
    // Inliers first in one half of the cases, last in the other: early stops happen in both.
    for (std::size_t k = 0; k < n; ++k) {
      const bool inlier = (k < n / 3) == (n % 2 == 0);
      const float delta = inlier ? 0.5F * height(rng) * 0.2F : 0.2F + std::abs(height(rng));
      zs[k] = (delta - plane.d - plane.normal.x() * xs[k] - plane.normal.y() * ys[k]) /
              plane.normal.z();
    }
    std::size_t exact = 0;
    for (std::size_t k = 0; k < n; ++k)
      exact += std::abs(plane.normal.x() * xs[k] + plane.normal.y() * ys[k] +
                        plane.normal.z() * zs[k] + plane.d) <= 0.12F;
    ASSERT_GT(n == 0 ? 1 : exact, 0U);
    for (const std::size_t bar : {std::size_t{0}, exact / 2,
                                  exact - std::min(exact, std::size_t{1}), exact, exact + 1, n}) {
      const std::size_t count =
          countInliersAbove(xs.data(), ys.data(), zs.data(), n, plane, 0.12F, bar);
      if (exact > bar)
        EXPECT_EQ(count, exact) << "n " << n << " bar " << bar;
      else
        EXPECT_LE(count, bar) << "n " << n << " bar " << bar;
    }
  }
}

TEST(ClassifyBase, HeightReferences) {
  GroundPlane tilted;
  tilted.normal = Eigen::Vector3f(0.0F, 0.0F, 1.0F);
  tilted.d = -0.2F;                           // floor at z = 0.2
  const Eigen::Vector3f p(1.0F, 0.0F, 0.4F);  // delta 0.2, z 0.4
  EXPECT_EQ(classifyBase(p, &tilted, 0.12F, 0.5F, HeightReference::kPlane), Label::kObstacle);
  EXPECT_EQ(classifyBase(p, &tilted, 0.12F, 0.5F, HeightReference::kBaseLink), Label::kObstacle);
  const Eigen::Vector3f q(1.0F, 0.0F, 0.65F);  // delta 0.45 (obstacle), z 0.65 (above)
  EXPECT_EQ(classifyBase(q, &tilted, 0.12F, 0.5F, HeightReference::kPlane), Label::kObstacle);
  EXPECT_EQ(classifyBase(q, &tilted, 0.12F, 0.5F, HeightReference::kBaseLink), Label::kAbove);
  const Eigen::Vector3f below(1.0F, 0.0F, 0.0F);  // delta -0.2
  EXPECT_EQ(classifyBase(below, &tilted, 0.12F, 0.5F, HeightReference::kPlane), Label::kNoise);
  // Without a plane nothing is ground; heights are base_link z.
  EXPECT_EQ(
      classifyBase(Eigen::Vector3f(1, 0, 0.0F), nullptr, 0.12F, 0.5F, HeightReference::kPlane),
      Label::kNoise);
  EXPECT_EQ(
      classifyBase(Eigen::Vector3f(1, 0, 0.3F), nullptr, 0.12F, 0.5F, HeightReference::kPlane),
      Label::kObstacle);
}

}  // namespace
}  // namespace pcl_greenseg::test
