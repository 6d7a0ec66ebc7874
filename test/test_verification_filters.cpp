#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pcl_greenseg/filters/curvature_filter.h"
#include "pcl_greenseg/filters/normal_consistency_filter.h"
#include "synthetic_scenes.h"

namespace pcl_greenseg::test {
namespace {

pcl::Normal normalAt(float tilt_degrees, float curvature) {
  const float t = tilt_degrees * static_cast<float>(M_PI) / 180.0F;
  pcl::Normal n;
  n.normal_x = std::sin(t);
  n.normal_y = 0.0F;
  n.normal_z = std::cos(t);
  n.curvature = curvature;
  return n;
}

struct Fixture {
  pcl::shared_ptr<Cloud> cloud = pcl::make_shared<Cloud>();
  pcl::shared_ptr<pcl::PointCloud<pcl::Normal>> normals =
      pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
  Fixture() {
    // rho = cos(tilt): 1.0, 0.966 (15 deg), 0.906 (25 deg), 0.866 (30 deg), 0 (90 deg), NaN
    const float tilts[] = {0.0F, 15.0F, 25.0F, 30.0F, 90.0F, 0.0F};
    const float kappas[] = {0.0F, 0.04F, 0.05F, 0.051F, 0.2F, 0.0F};
    for (int k = 0; k < 6; ++k) {
      auto p = point(static_cast<float>(k), 0.0F, 0.0F);
      p.label = 1;
      cloud->push_back(p);
      normals->push_back(normalAt(tilts[k], kappas[k]));
    }
    (*normals)[5].normal_x = std::numeric_limits<float>::quiet_NaN();  // no local surface
    cloud->width = 3;
    cloud->height = 2;
  }
};

TEST(NormalConsistencyFilter, KeepsRhoAtLeastRhoMin) {
  Fixture f;
  NormalConsistencyFilter<pcl::PointXYZL> filter(true);
  filter.setInputCloud(f.cloud);
  filter.setInputNormals(f.normals);
  filter.setPlaneNormal(Eigen::Vector3f(0.0F, 0.0F, 2.0F));  // normalised internally
  filter.setRhoMin(0.9F);
  pcl::Indices kept;
  filter.filter(kept);
  EXPECT_EQ(kept, (pcl::Indices{0, 1, 2}));
  EXPECT_EQ(*filter.getRemovedIndices(), (pcl::Indices{3, 4, 5}));

  filter.setNegative(true);
  filter.filter(kept);
  EXPECT_EQ(kept, (pcl::Indices{3, 4}));  // the point without a surface is never returned

  // |m.n|: a flipped plane normal gives the same answer.
  filter.setNegative(false);
  filter.setPlaneNormal(Eigen::Vector3f(0.0F, 0.0F, -1.0F));
  filter.filter(kept);
  EXPECT_EQ(kept, (pcl::Indices{0, 1, 2}));
}

TEST(NormalConsistencyFilter, KeepOrganizedAndIndices) {
  Fixture f;
  NormalConsistencyFilter<pcl::PointXYZL> filter;
  filter.setInputCloud(f.cloud);
  filter.setInputNormals(f.normals);
  filter.setRhoMin(0.9F);
  filter.setIndices(pcl::make_shared<pcl::Indices>(pcl::Indices{1, 3}));
  pcl::Indices kept;
  filter.filter(kept);
  EXPECT_EQ(kept, (pcl::Indices{1}));

  filter.setIndices(pcl::IndicesPtr());
  filter.setKeepOrganized(true);
  Cloud out;
  filter.filter(out);
  ASSERT_EQ(out.width, 3U);
  ASSERT_EQ(out.height, 2U);
  EXPECT_FLOAT_EQ(out[2].x, 2.0F);
  EXPECT_TRUE(std::isnan(out[3].x));
  EXPECT_EQ(out[3].label, 1U);  // labels survive, as in pcl::FilterIndices
}

TEST(NormalConsistencyFilter, MismatchedNormalsRemoveEverything) {
  Fixture f;
  f.normals->resize(2);
  NormalConsistencyFilter<pcl::PointXYZL> filter;
  filter.setInputCloud(f.cloud);
  filter.setInputNormals(f.normals);
  pcl::Indices kept;
  filter.filter(kept);
  EXPECT_TRUE(kept.empty());
}

TEST(CurvatureFilter, KeepsKappaAtMostKappaMax) {
  Fixture f;
  CurvatureFilter<pcl::PointXYZL> filter(true);
  filter.setInputCloud(f.cloud);
  filter.setInputNormals(f.normals);
  filter.setKappaMax(0.05F);
  pcl::Indices kept;
  filter.filter(kept);
  EXPECT_EQ(kept, (pcl::Indices{0, 1, 2}));
  EXPECT_EQ(*filter.getRemovedIndices(), (pcl::Indices{3, 4, 5}));
  filter.setNegative(true);
  filter.filter(kept);
  EXPECT_EQ(kept, (pcl::Indices{3, 4}));
}

}  // namespace
}  // namespace pcl_greenseg::test
