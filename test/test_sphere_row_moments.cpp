// SphereRowMoments: the box path's sampled sphere, eight lanes at a time, against the
// moments summed one point at a time in double.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <pcl/point_types.h>

#include "pcl_greenseg/features/sphere_row_copies.h"
#include "pcl_greenseg/features/sphere_row_moments.h"

namespace {

using pcl_greenseg::SphereRowMoments;

struct SampleRow {
  std::vector<float> x, y, z;
};

/// n points scattered over a 12 cm cube around the centre, some not valid (kFar or NaN),
/// padded by the kLanes - 1 floats the sums may read past the run, with values that
/// would count if they were read as points.
SampleRow scatter(int n, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> offset(-0.06F, 0.06F);
  SampleRow run;
  for (int k = 0; k < n + SphereRowMoments::kLanes - 1; ++k) {
    float px = 1.0F + offset(random), py = -0.5F + offset(random), pz = 0.2F + offset(random);
    if (k < n && k % 11 == 3) px = SphereRowMoments::kFar;
    if (k < n && k % 13 == 5) py = std::numeric_limits<float>::quiet_NaN();
    if (k >= n) px = 1.0F, py = -0.5F, pz = 0.2F;  // the centre itself: must not count
    run.x.push_back(px);
    run.y.push_back(py);
    run.z.push_back(pz);
  }
  return run;
}

TEST(SphereRowMoments, TheLanesSumWhatAPointByPointLoopSums) {
  const float cx = 1.0F, cy = -0.5F, cz = 0.2F, r2 = 0.05F * 0.05F;
  for (const int n : {0, 1, 7, 8, 9, 16, 37, 250}) {
    const SampleRow run = scatter(n, 17U + static_cast<unsigned>(n));
    SphereRowMoments moments;
    // Two runs into the same lanes, as a sphere adds its rows.
    const int half = n / 2;
    moments.add(run.x.data(), run.y.data(), run.z.data(), half, cx, cy, cz, r2);
    moments.add(run.x.data() + half, run.y.data() + half, run.z.data() + half, n - half, cx, cy, cz,
                r2);
    double sums[SphereRowMoments::kChannels];
    moments.total(sums);
    double expected[SphereRowMoments::kChannels] = {};
    for (int k = 0; k < n; ++k) {
      const float dx = run.x[k] - cx, dy = run.y[k] - cy, dz = run.z[k] - cz;
      if (!(dx * dx + dy * dy + dz * dz < r2)) continue;  // Eq. 10, NaN never inside
      const double d[3] = {dx, dy, dz};
      expected[0] += 1.0;
      for (int a = 0; a < 3; ++a) expected[1 + a] += d[a];
      expected[4] += d[0] * d[0], expected[5] += d[0] * d[1], expected[6] += d[0] * d[2];
      expected[7] += d[1] * d[1], expected[8] += d[1] * d[2], expected[9] += d[2] * d[2];
    }
    EXPECT_EQ(sums[0], expected[0]) << n;
    if (n >= 37) {
      EXPECT_GT(expected[0], 2.0) << n;  // the scatter puts points inside
    }
    for (int c = 1; c < SphereRowMoments::kChannels; ++c)
      EXPECT_NEAR(sums[c], expected[c], 1e-6 * (1.0 + std::abs(expected[c]))) << n << ' ' << c;
  }
}

TEST(SphereRowMoments, RunsInOneCallSumWhatOneCallEachSums) {
  // A window's rows handed over at once: the same lanes, bit for bit, in the same order.
  const float cx = 1.0F, cy = -0.5F, cz = 0.2F, r2 = 0.05F * 0.05F;
  const SampleRow all = scatter(400, 5U);
  const std::vector<SphereRowMoments::Run> runs = {{0, 13},  {13, 0},    {20, 8},  {40, 1},
                                                   {41, 77}, {200, 150}, {390, 10}};
  SphereRowMoments one_by_one, at_once;
  for (auto* moments : {&one_by_one, &at_once})  // lanes that hold sums already
    moments->add(all.x.data(), all.y.data(), all.z.data(), 60, cx, cy, cz, r2);
  for (const auto& run : runs)
    one_by_one.add(all.x.data() + run.at, all.y.data() + run.at, all.z.data() + run.at, run.count,
                   cx, cy, cz, r2);
  at_once.addRuns(all.x.data(), all.y.data(), all.z.data(), runs.data(),
                  static_cast<int>(runs.size()), cx, cy, cz, r2);
  for (int c = 0; c < SphereRowMoments::kChannels; ++c)
    for (int l = 0; l < SphereRowMoments::kLanes; ++l)
      EXPECT_EQ(at_once.lanes[c][l], one_by_one.lanes[c][l]) << c << ' ' << l;
  double sums[SphereRowMoments::kChannels];
  at_once.total(sums);
  EXPECT_GT(sums[0], 10.0);  // points inside: the comparison is not of zeros
}

TEST(SphereRowMoments, NothingCountsWithoutPoints) {
  const std::vector<float> far(SphereRowMoments::kLanes * 3, SphereRowMoments::kFar);
  SphereRowMoments moments;
  moments.add(far.data(), far.data(), far.data(), 2 * SphereRowMoments::kLanes, 0.0F, 0.0F, 0.0F,
              1.0F);
  double sums[SphereRowMoments::kChannels];
  moments.total(sums);
  for (const double sum : sums) EXPECT_EQ(sum, 0.0);
}

TEST(SphereRowCopies, EachRowIsItsEvenColumnsThenItsOddOnesFarWhereNotValid) {
  // 3 x 2: x = 10 v + u, y = -x, z = 2 x; pixel (1, 0) not valid. An odd width leaves the
  // odd half one entry it does not fill: far, as the kLanes of padding at the end.
  pcl::PointCloud<pcl::PointXYZ> cloud(3, 2);
  for (int v = 0; v < 2; ++v)
    for (int u = 0; u < 3; ++u) {
      const auto value = static_cast<float>(10 * v + u);
      cloud.at(u, v) = pcl::PointXYZ(value, -value, 2.0F * value);
    }
  std::vector<std::uint8_t> valid(6, 1);
  valid[1] = 0;
  std::vector<float> x(100, 7.0F), y, z;  // a longer buffer of another frame: cut to size
  pcl_greenseg::copyRowsByParity(cloud, valid, x, y, z);
  constexpr float far = SphereRowMoments::kFar;
  const std::vector<float> expected_x = {0, 2, far, far, 10, 12, 11, far};
  ASSERT_EQ(x.size(), expected_x.size() + SphereRowMoments::kLanes);
  for (std::size_t k = 0; k < expected_x.size(); ++k) {
    EXPECT_EQ(x[k], expected_x[k]) << k;
    EXPECT_EQ(y[k], expected_x[k] == far ? far : -expected_x[k]) << k;
    EXPECT_EQ(z[k], expected_x[k] == far ? far : 2.0F * expected_x[k]) << k;
  }
  for (std::size_t k = expected_x.size(); k < x.size(); ++k) EXPECT_EQ(x[k], far) << k;
}

TEST(SphereRowCopies, RowsCopiedOneByOneInAnyOrderAreTheWholeCopy) {
  // What FullResolutionSphereRefinement does: size once, copy the rows a sphere reads.
  pcl::PointCloud<pcl::PointXYZ> cloud(5, 4);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    cloud[i] = pcl::PointXYZ(static_cast<float>(i), 0.5F * static_cast<float>(i), 1.0F);
  std::vector<std::uint8_t> valid(cloud.size(), 1);
  valid[7] = valid[12] = 0;
  std::vector<float> x, y, z, rx(3, 9.0F), ry, rz;
  pcl_greenseg::copyRowsByParity(cloud, valid, x, y, z);
  pcl_greenseg::sizeRowCopies(cloud, rx, ry, rz);
  for (const std::size_t v : {3U, 0U, 2U})
    pcl_greenseg::copyRowByParity(cloud, valid, v, rx, ry, rz);
  ASSERT_EQ(rx.size(), x.size());
  const std::size_t row_size = 2 * 3;  // two halves of ceil(5 / 2)
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (k / row_size == 1 && k < 4 * row_size) continue;  // row 1: not copied
    EXPECT_EQ(rx[k], x[k]) << k;
    EXPECT_EQ(ry[k], y[k]) << k;
    EXPECT_EQ(rz[k], z[k]) << k;
  }
  EXPECT_EQ(rx.back(), SphereRowMoments::kFar);  // the padding, set by sizeRowCopies
}

}  // namespace
