#include "pcl_greenseg/features/neighbourhood_bracket.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace pcl_greenseg {

namespace {

/// sum_k (x^T (q_k - c))^2 over the points behind `s` (moments about p), c = p + e.
double energyAlong(const NeighbourhoodBracket::Moments& s, const Eigen::Vector3d& x,
                   const Eigen::Vector3d& e) {
  Eigen::Matrix3d dd;
  dd << s[4], s[5], s[6], s[5], s[7], s[8], s[6], s[8], s[9];
  const double xe = x.dot(e);
  return x.dot(dd * x) - 2.0 * xe * x.dot(Eigen::Vector3d(s[1], s[2], s[3])) + s[0] * xe * xe;
}

/// Scatter about the points' own mean, sum (q - mu)(q - mu)^T.
Eigen::Matrix3d scatter(const NeighbourhoodBracket::Moments& s, Eigen::Vector3d& mean) {
  mean = Eigen::Vector3d(s[1], s[2], s[3]) / s[0];
  Eigen::Matrix3d dd;
  dd << s[4], s[5], s[6], s[5], s[7], s[8], s[6], s[8], s[9];
  return dd - s[0] * mean * mean.transpose();
}

}  // namespace

NeighbourhoodBracket::Verdict NeighbourhoodBracket::decide(
    const Moments& inner, const Moments& outer, const Eigen::Vector3d& n, pcl::Normal& out,
    int& count, int needed_low, int needed_high, const RaisedRule* raised) const {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  const Thresholds& t = thresholds_;
  const double n_low = std::max(3, needed_low > 0 ? needed_low : t.n_neighbors);
  const double n_min = std::max(3, needed_high > 0 ? needed_high : t.n_neighbors);
  if (outer[0] < n_low) {  // even the superset is too small: no normal, noise
    out.normal_x = out.normal_y = out.normal_z = out.curvature = kNaN;
    count = static_cast<int>(std::lround(outer[0]));
    return Verdict::kNoise;
  }
  if (inner[0] < n_min) return Verdict::kUncertain;

  Eigen::Vector3d inner_mean, outer_mean;
  const Eigen::Matrix3d m_inner = scatter(inner, inner_mean);
  const double trace_upper = scatter(outer, outer_mean).trace();  // >= tr M_N
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(m_inner);
  const Eigen::Vector3d lambda = solver.eigenvalues();  // ascending, lower bounds of M_N's
  const double trace_lower = lambda.sum();              // tr M_inner <= tr M_N
  // The exact path takes no normal when lambda_1 <= 1e-12 lambda_2: certify far from that.
  if (!(lambda(1) > 1e-9 * trace_upper && trace_lower > 0.0)) return Verdict::kUncertain;
  const Eigen::Vector3d m = solver.eigenvectors().col(0);

  // lambda_0(M_N) <= its Rayleigh quotient at m, which outer bounds.
  const double lambda0_upper = energyAlong(outer, m, inner_mean);
  const double kappa_lower = std::max(0.0, lambda(0)) / trace_upper;  // Eq. 15
  const double kappa_upper = lambda0_upper / trace_lower;
  // n^T M_N n >= lambda_1 sin^2(theta) and <= lambda_0 + lambda_2 sin^2(theta).
  const double sin2_upper = energyAlong(outer, n, inner_mean) / lambda(1);
  const double sin2_lower = std::max(0.0, (n.dot(m_inner * n) - lambda0_upper) / trace_upper);
  const double rho_lower = std::sqrt(std::max(0.0, 1.0 - sin2_upper));  // Eq. 13
  const double rho_upper = std::sqrt(std::max(0.0, 1.0 - sin2_lower));

  const double up = 1.0 + kSlack, down = 1.0 - kSlack;
  Verdict verdict = Verdict::kUncertain;
  if (rho_lower >= t.rho_min * up && kappa_upper <= t.kappa_max * down) {
    if (raised) {  // rejected when kappa > raised->kappa and rho < raised->rho_min
      const double kappa_r = raised->kappa, rho_r = raised->rho_min;
      const bool may_reject = kappa_upper > kappa_r * down && rho_lower < rho_r * up;
      const bool may_pass = kappa_lower <= kappa_r * up || rho_upper >= rho_r * down;
      if (may_reject && may_pass) return Verdict::kUncertain;
    }
    verdict = Verdict::kCandidate;
  } else if (rho_upper < t.rho_min * down || kappa_lower > t.kappa_max * up) {
    if (kappa_lower > t.kappa_noise * up)
      verdict = Verdict::kNoise;
    else if (kappa_upper <= t.kappa_noise * down)
      verdict = Verdict::kObstacle;
  }
  if (verdict == Verdict::kUncertain) return verdict;

  // inner's own normal and kappa lie inside the bounds, so they filter to the same verdict.
  const Eigen::Vector3d up_normal = m.z() < 0.0 ? Eigen::Vector3d(-m) : m;
  out.normal_x = static_cast<float>(up_normal.x());
  out.normal_y = static_cast<float>(up_normal.y());
  out.normal_z = static_cast<float>(up_normal.z());
  out.curvature = static_cast<float>(std::max(0.0, lambda(0)) / trace_lower);
  count = static_cast<int>(std::lround(inner[0]));
  return verdict;
}

}  // namespace pcl_greenseg
