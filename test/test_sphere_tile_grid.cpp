// SphereTileGrid against brute force: on seeded random depth images with holes, steps and
// sizes that are not whole tiles, the tile bracket contains the sphere of Eq. 10 and lies in
// it, and the bracket plus its straddling quads tested point by point is the sphere exactly,
// whatever the group a point is queried in.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "pcl_greenseg/features/sphere_tile_grid.h"

namespace pcl_greenseg::test {
namespace {

constexpr int kChannels = SphereTileGrid::kChannels;

/// A depth image seen by a pinhole camera at the origin: a tilted floor with noise, a box
/// standing on it (a depth step) and holes. Invalid pixels are NaN.
struct Image {
  int width = 0, height = 0;
  std::vector<Eigen::Vector3f> points;
  bool valid(int i) const { return std::isfinite(points[i].x()); }
};

Image makeImage(int width, int height, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> unit(0.0F, 1.0F);
  std::normal_distribution<float> noise(0.0F, 0.002F);
  Image image;
  image.width = width;
  image.height = height;
  const float f = 0.8F * static_cast<float>(width);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const float x = (static_cast<float>(u) - width / 2.0F) / f;
      const float y = (static_cast<float>(v) - height / 2.0F) / f;
      float z = 0.6F + 0.4F * static_cast<float>(v) / height + noise(random);        // a slope
      if (u > width / 2 && u < width / 2 + width / 6 && v > height / 3) z -= 0.08F;  // a step
      if (unit(random) < 0.05F) z = std::numeric_limits<float>::quiet_NaN();         // holes
      image.points.emplace_back(x * z, y * z, z);
    }
  }
  return image;
}

void bruteForce(const Image& image, const Eigen::Vector3f& p, float r2, double* s) {
  for (int c = 0; c < kChannels; ++c) s[c] = 0.0;
  for (int i = 0; i < image.width * image.height; ++i) {
    if (!image.valid(i)) continue;
    const Eigen::Vector3f d = image.points[i] - p;
    float d2 = d.x() * d.x();  // FLANN's order
    d2 += d.y() * d.y();
    d2 += d.z() * d.z();
    if (!(d2 < r2)) continue;
    const Eigen::Vector3d e = d.cast<double>();
    s[0] += 1.0, s[1] += e.x(), s[2] += e.y(), s[3] += e.z();
    s[4] += e.x() * e.x(), s[5] += e.x() * e.y(), s[6] += e.x() * e.z();
    s[7] += e.y() * e.y(), s[8] += e.y() * e.z(), s[9] += e.z() * e.z();
  }
}

SphereTileGrid build(const Image& image) {
  SphereTileGrid grid;
  grid.reset(image.width, image.height, Eigen::Vector3f::Zero());
  for (int i = 0; i < image.width * image.height; ++i)
    if (image.valid(i)) grid.setPoint(static_cast<std::size_t>(i), image.points[i]);
  grid.build();
  return grid;
}

// Sizes that are not whole tiles or super-tiles exercise the padded edges.
class SphereTileGridTest : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(SphereTileGridTest, BracketHoldsTheSphereAndTheStraddlingQuadsCompleteIt) {
  const auto [width, height] = GetParam();
  const Image image = makeImage(width, height, 11U + width);
  SphereTileGrid grid = build(image);
  std::mt19937 random(5);
  std::uniform_int_distribution<int> pixel(0, width * height - 1);
  const float r = 0.05F, r2 = r * r;
  SphereTileGrid::Scratch scratch;
  int tested = 0, straddled = 0;
  while (tested < 200) {
    const int i = pixel(random);
    if (!image.valid(i)) continue;
    ++tested;
    const Eigen::Vector3f p = image.points[i];
    double exact[kChannels];
    bruteForce(image, p, r2, exact);
    // The whole image as the window: conservative by construction.
    grid.classifyGroup(scratch, p, p, r2, 0, 0, width - 1, height - 1);
    double inner[kChannels] = {}, outer[kChannels] = {};
    grid.pointBracket(scratch, p, r2, inner, outer);
    ASSERT_LE(inner[0], exact[0]) << "pixel " << i;
    ASSERT_GE(outer[0], exact[0]) << "pixel " << i;
    if (outer[0] > inner[0]) ++straddled;
    grid.addStraddlingPoints(scratch, p, r2, inner);
    ASSERT_EQ(inner[0], exact[0]) << "pixel " << i;
    for (int c = 1; c < kChannels; ++c)
      ASSERT_NEAR(inner[c], exact[c], 1e-6 * std::max(1.0, std::abs(exact[c])))
          << "pixel " << i << " channel " << c;
  }
  EXPECT_GT(straddled, tested / 2);  // the quads really are tested point by point
}

INSTANTIATE_TEST_SUITE_P(Sizes, SphereTileGridTest,
                         ::testing::Values(std::make_pair(96, 64), std::make_pair(101, 67),
                                           std::make_pair(37, 29)));

TEST(SphereTileGrid, AGroupGivesEachPointItsOwnSphere) {
  const Image image = makeImage(120, 90, 3U);
  SphereTileGrid grid = build(image);
  const float r2 = 0.05F * 0.05F;
  // The valid points of one 4 x 4 tile on the step's edge, as a group.
  std::vector<Eigen::Vector3f> group;
  for (int v = 40; v < 44; ++v)
    for (int u = 60; u < 64; ++u)
      if (image.valid(v * 120 + u)) group.push_back(image.points[v * 120 + u]);
  ASSERT_GT(group.size(), 8U);
  Eigen::Vector3f lo = group.front(), hi = group.front();
  for (const auto& p : group) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  SphereTileGrid::Scratch scratch;
  grid.classifyGroup(scratch, lo, hi, r2, 0, 0, 119, 89);
  double group_inner[kChannels] = {}, group_outer[kChannels] = {};
  grid.groupBracket(scratch, lo, group_inner, group_outer);
  for (const auto& p : group) {
    double exact[kChannels];
    bruteForce(image, p, r2, exact);
    EXPECT_LE(group_inner[0], exact[0]);
    EXPECT_GE(group_outer[0], exact[0]);
    double inner[kChannels] = {}, outer[kChannels] = {};
    grid.pointBracket(scratch, p, r2, inner, outer);
    grid.addStraddlingPoints(scratch, p, r2, inner);
    EXPECT_EQ(inner[0], exact[0]);
    EXPECT_NEAR(inner[9], exact[9], 1e-6 * std::max(1.0, exact[9]));
  }
}

}  // namespace
}  // namespace pcl_greenseg::test
