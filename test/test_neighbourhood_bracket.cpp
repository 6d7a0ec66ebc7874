// NeighbourhoodBracket: the verification stage's label (Eqs. 13-16, the noise rule of
// Eq. 21) proven from two point sets inner ⊆ N ⊆ outer. Checked against the label of N
// itself, computed directly, on hand-built neighbourhoods and on seeded random brackets.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>

#include "pcl_greenseg/features/neighbourhood_bracket.h"

namespace pcl_greenseg::test {
namespace {

using Verdict = NeighbourhoodBracket::Verdict;
using Points = std::vector<Eigen::Vector3d>;

const Eigen::Vector3d kUp(0.0, 0.0, 1.0);

void momentsAbout(const Points& points, const Eigen::Vector3d& p,
                  NeighbourhoodBracket::Moments& s) {
  for (int c = 0; c < 10; ++c) s[c] = 0.0;
  for (const auto& q : points) {
    const Eigen::Vector3d d = q - p;
    s[0] += 1.0, s[1] += d.x(), s[2] += d.y(), s[3] += d.z();
    s[4] += d.x() * d.x(), s[5] += d.x() * d.y(), s[6] += d.x() * d.z();
    s[7] += d.y() * d.y(), s[8] += d.y() * d.z(), s[9] += d.z() * d.z();
  }
}

struct Exact {
  Verdict verdict = Verdict::kNoise;
  double rho = 0.0, kappa = 0.0;
};

/// The label of N computed directly (Eqs. 11-16, 21).
Exact exactLabel(const Points& points, const Eigen::Vector3d& n,
                 const NeighbourhoodBracket::Thresholds& t) {
  Exact exact;
  if (static_cast<int>(points.size()) < t.n_neighbors) return exact;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& q : points) mean += q;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const auto& q : points) c += (q - mean) * (q - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(c);
  exact.kappa = solver.eigenvalues()(0) / solver.eigenvalues().sum();
  exact.rho = std::abs(solver.eigenvectors().col(0).dot(n));
  if (exact.rho >= t.rho_min && exact.kappa <= t.kappa_max)
    exact.verdict = Verdict::kCandidate;
  else
    exact.verdict = exact.kappa > t.kappa_noise ? Verdict::kNoise : Verdict::kObstacle;
  return exact;
}

/// The verdict the downstream filters give the bracket's output (Eqs. 13-16, 21).
Verdict filtered(const pcl::Normal& out, int count, const Eigen::Vector3d& n,
                 const NeighbourhoodBracket::Thresholds& t) {
  if (!std::isfinite(out.normal_x) || count < t.n_neighbors) return Verdict::kNoise;
  const double rho = std::abs(out.normal_x * n.x() + out.normal_y * n.y() + out.normal_z * n.z());
  if (rho >= t.rho_min && out.curvature <= t.kappa_max) return Verdict::kCandidate;
  return out.curvature > t.kappa_noise ? Verdict::kNoise : Verdict::kObstacle;
}

/// Grid points of the plane through the origin with normal `normal`, within radius r.
Points disk(const Eigen::Vector3d& normal, double r, double step) {
  const Eigen::Vector3d a = normal.unitOrthogonal(), b = normal.cross(a);
  Points points;
  for (double x = -r; x <= r; x += step)
    for (double y = -r; y <= r; y += step)
      if (x * x + y * y < r * r) points.push_back(x * a + y * b);
  return points;
}

Verdict decideWithBothSets(const Points& points, pcl::Normal& out, int& count) {
  NeighbourhoodBracket::Moments s;
  momentsAbout(points, Eigen::Vector3d::Zero(), s);
  return NeighbourhoodBracket(NeighbourhoodBracket::Thresholds()).decide(s, s, kUp, out, count);
}

TEST(NeighbourhoodBracket, AFloorDiskIsACandidateWithItsOwnNormal) {
  const Points floor = disk(kUp, 0.05, 0.005);
  pcl::Normal out;
  int count = 0;
  EXPECT_EQ(decideWithBothSets(floor, out, count), Verdict::kCandidate);
  EXPECT_EQ(count, static_cast<int>(floor.size()));
  EXPECT_NEAR(out.normal_z, 1.0F, 1e-6F);
  EXPECT_NEAR(out.curvature, 0.0F, 1e-6F);
}

TEST(NeighbourhoodBracket, AWallIsRejectedGroundThatBecomesAnObstacle) {
  const Points wall = disk(Eigen::Vector3d::UnitX(), 0.05, 0.005);  // rho = 0, kappa = 0
  pcl::Normal out;
  int count = 0;
  EXPECT_EQ(decideWithBothSets(wall, out, count), Verdict::kObstacle);
  EXPECT_NEAR(out.normal_z, 0.0F, 1e-6F);
}

TEST(NeighbourhoodBracket, IsotropicScatterIsNoise) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-0.03, 0.03);
  Points ball;
  while (ball.size() < 400) {
    const Eigen::Vector3d q(coordinate(random), coordinate(random), coordinate(random));
    if (q.norm() < 0.03) ball.push_back(q);
  }
  pcl::Normal out;
  int count = 0;
  EXPECT_EQ(decideWithBothSets(ball, out, count), Verdict::kNoise);
  EXPECT_GT(out.curvature, 0.25F);
}

TEST(NeighbourhoodBracket, TooFewPointsEvenInTheOuterSetIsNoiseWithoutANormal) {
  Points few = disk(kUp, 0.05, 0.02);  // a handful of points
  ASSERT_LT(few.size(), 30U);
  pcl::Normal out;
  int count = 0;
  EXPECT_EQ(decideWithBothSets(few, out, count), Verdict::kNoise);
  EXPECT_TRUE(std::isnan(out.normal_x));
  EXPECT_EQ(count, static_cast<int>(few.size()));
}

TEST(NeighbourhoodBracket, AnInnerSetBelowTheNeighbourCountLeavesItOpen) {
  const Points floor = disk(kUp, 0.05, 0.005);
  const Points few(floor.begin(), floor.begin() + 20);
  NeighbourhoodBracket::Moments inner, outer;
  momentsAbout(few, Eigen::Vector3d::Zero(), inner);
  momentsAbout(floor, Eigen::Vector3d::Zero(), outer);
  pcl::Normal out;
  int count = 0;
  EXPECT_EQ(NeighbourhoodBracket(NeighbourhoodBracket::Thresholds())
                .decide(inner, outer, kUp, out, count),
            Verdict::kUncertain);
}

/// A seeded patch like the image's: 900 points of a plane tilted by `tilt` (radians, about
/// y) with depth noise sigma, and an object's side face beyond x = wall_at; its sphere N of
/// r = 5 cm and a bracket of N as image tiles give one: within a band of random half width
/// about the sphere's surface a point may be left out of inner, or taken into outer although
/// it lies beyond r.
struct RandomBracket {
  Points sphere;
  NeighbourhoodBracket::Moments inner, outer;
};
RandomBracket randomBracket(std::mt19937& random, double tilt, double sigma, double wall_at) {
  constexpr double r = 0.05;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  Points all;
  for (int k = 0; k < 900; ++k) {
    const double x = (2.0 * unit(random) - 1.0) * 1.3 * r, y = (2.0 * unit(random) - 1.0) * 1.3 * r;
    Eigen::Vector3d q(x, y, std::tan(tilt) * x + sigma * noise(random));
    if (x > wall_at) q = Eigen::Vector3d(wall_at, y, (x - wall_at) * 1.5);  // the side face
    all.push_back(q);
  }
  const double w = 0.2 * r * unit(random);
  RandomBracket b;
  Points inner, outer;
  for (const auto& q : all) {
    const double d = q.norm();
    const bool in = d < r, band = std::abs(d - r) < w;
    if (in) b.sphere.push_back(q);
    if (in && !(band && unit(random) < 0.5)) inner.push_back(q);
    if (in || (band && unit(random) < 0.5)) outer.push_back(q);
  }
  momentsAbout(inner, Eigen::Vector3d::Zero(), b.inner);
  momentsAbout(outer, Eigen::Vector3d::Zero(), b.outer);
  return b;
}

// Seeded random brackets around floor patches with an object edge, a step or a slope:
// whatever the bracket proves is N's label, and its output filters to that label.
TEST(NeighbourhoodBracket, EveryVerdictIsTheLabelOfTheNeighbourhoodItBrackets) {
  std::mt19937 random(20261217);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const NeighbourhoodBracket::Thresholds t;
  const NeighbourhoodBracket bracket(t);
  int decided = 0, trials = 0;
  int per_verdict[4] = {};
  for (int trial = 0; trial < 3000; ++trial) {
    const double r = 0.05;
    const double tilt = 1.2 * unit(random);  // radians: up to 69 degrees of slope
    const double sigma = 0.004 * unit(random);
    const double wall_at = 2.0 * r * unit(random) - 0.5 * r;  // an object side, maybe none
    const RandomBracket b = randomBracket(random, tilt, sigma, wall_at);
    const Points& sphere = b.sphere;
    const NeighbourhoodBracket::Moments &si = b.inner, &so = b.outer;
    pcl::Normal out;
    int count = 0;
    const Verdict verdict = bracket.decide(si, so, kUp, out, count);
    ++trials;
    if (verdict == Verdict::kUncertain) continue;
    ++decided;
    ++per_verdict[static_cast<int>(verdict)];
    const Exact exact = exactLabel(sphere, kUp, t);
    ASSERT_EQ(verdict, exact.verdict) << "trial " << trial << ": rho " << exact.rho << ", kappa "
                                      << exact.kappa << ", |N| " << sphere.size();
    ASSERT_EQ(filtered(out, count, kUp, t), verdict) << "trial " << trial;
  }
  // The test means something only if the bracket decides often, and all three ways.
  EXPECT_GT(decided, trials / 4);
  EXPECT_GT(per_verdict[static_cast<int>(Verdict::kCandidate)], 0);
  EXPECT_GT(per_verdict[static_cast<int>(Verdict::kObstacle)], 0);
}

TEST(NeighbourhoodBracket, ACandidateIsOnlyDecidedWhenTheRaisedRuleCannotTurnIt) {
  // Points the raised rule filters too: a candidate of rho_min and kappa_max whose bounds
  // straddle the rule's rho_min (0.97, 14 degrees) and kappa (0.03) is left to the exact
  // sphere, so that the rule, applied to the bracket's output, says what it says of N.
  std::mt19937 random(20261223);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const NeighbourhoodBracket::Thresholds t;
  const NeighbourhoodBracket bracket(t);
  const RaisedRule rule{0.01F, 0.97F, 0.03F};
  const auto ruled = [&](Verdict verdict, double rho, double kappa) {
    const bool rejected = kappa > rule.kappa && rho < rule.rho_min;
    return verdict == Verdict::kCandidate && rejected ? Verdict::kObstacle : verdict;
  };
  int candidates = 0, held_back = 0, wrong_without = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    const double tilt = 0.45 * unit(random);    // around the rule's 14 degrees
    const double sigma = 0.009 * unit(random);  // kappa up to kappa_max, around the rule's 0.03
    const RandomBracket b = randomBracket(random, tilt, sigma, 1.0);  // no side face
    const Points& sphere = b.sphere;
    const NeighbourhoodBracket::Moments &si = b.inner, &so = b.outer;
    const Exact exact = exactLabel(sphere, kUp, t);
    const Verdict truth = ruled(exact.verdict, exact.rho, exact.kappa);
    // The verdict the filters and the rule give a decided bracket's output.
    const auto outcome = [&](const RaisedRule* with, Verdict& verdict) {
      pcl::Normal out;
      int count = 0;
      verdict = bracket.decide(si, so, kUp, out, count, 0, 0, with);
      const double rho =
          std::abs(out.normal_x * kUp.x() + out.normal_y * kUp.y() + out.normal_z * kUp.z());
      return ruled(filtered(out, count, kUp, t), rho, out.curvature);
    };
    Verdict plain = Verdict::kUncertain, guarded = Verdict::kUncertain;
    const Verdict unguarded_outcome = outcome(nullptr, plain);
    const Verdict guarded_outcome = outcome(&rule, guarded);
    if (plain != Verdict::kUncertain && unguarded_outcome != truth) ++wrong_without;
    if (guarded == Verdict::kUncertain) {
      held_back += plain == Verdict::kCandidate ? 1 : 0;
      continue;
    }
    ASSERT_EQ(guarded_outcome, truth)
        << "trial " << trial << ": rho " << exact.rho << ", kappa " << exact.kappa;
    candidates += guarded == Verdict::kCandidate ? 1 : 0;
  }
  // Candidates are decided, some wait for the exact sphere, and without the rule's bounds
  // some decided labels would be wrong (measured: 2791, 680 and 8 of 6000).
  EXPECT_GT(candidates, 100);
  EXPECT_GT(held_back, 20);
  EXPECT_GT(wrong_without, 0);
}

}  // namespace
}  // namespace pcl_greenseg::test
