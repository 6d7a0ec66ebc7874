#pragma once

// The smallest eigenpair of a neighbourhood's covariance (Eqs. 11, 12, 15), shared by the
// estimators that form their covariances from moment sums.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Core>

namespace pcl_greenseg {

namespace surface_detail {

/// Normal (z up) and kappa of a covariance (Eqs. 12, 15); false when the neighbourhood
/// has no unique normal. Only the smallest eigenpair is needed: lambda_0 by Newton's method
/// on the characteristic polynomial from 0 (it converges monotonically to the smallest
/// root), m from the largest cross product of two rows of C - lambda_0 I.
inline bool surfaceOf(const Eigen::Matrix3d& covariance, pcl::Normal& out) {
  const double trace = covariance.trace();
  if (!(trace > 0.0)) return false;
  const Eigen::Matrix3d c = covariance * (1.0 / trace);  // unit trace: the scale is kappa's
  const double c1 = c(0, 0) * c(1, 1) + c(0, 0) * c(2, 2) + c(1, 1) * c(2, 2) - c(0, 1) * c(0, 1) -
                    c(0, 2) * c(0, 2) - c(1, 2) * c(1, 2);
  const double c0 = c.determinant();
  // p(x) = x^3 - x^2 + c1 x - c0, p(0) = -c0 <= 0, increasing and concave up to lambda_0.
  double lambda = 0.0;
  for (int k = 0; k < 8; ++k) {
    const double value = ((lambda - 1.0) * lambda + c1) * lambda - c0;
    const double slope = (3.0 * lambda - 2.0) * lambda + c1;
    if (!(slope > 1e-15)) break;
    const double step = value / slope;
    lambda -= step;
    if (std::abs(step) <= 1e-12) break;
  }
  if (!(c1 > 1e-12)) return false;  // lambda_1 lambda_2 ~ c1: collinear or a single point
  const Eigen::Matrix3d a = c - lambda * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d r0 = a.row(0), r1 = a.row(1), r2 = a.row(2);
  Eigen::Vector3d m = r0.cross(r1);
  double best = m.squaredNorm();
  const Eigen::Vector3d m02 = r0.cross(r2), m12 = r1.cross(r2);
  if (m02.squaredNorm() > best) {
    m = m02;
    best = m02.squaredNorm();
  }
  if (m12.squaredNorm() > best) {
    m = m12;
    best = m12.squaredNorm();
  }
  if (!(best > 0.0)) return false;
  m /= std::sqrt(best);  // Eq. 12
  if (m.z() < 0.0) m = -m;
  out.normal_x = static_cast<float>(m.x());
  out.normal_y = static_cast<float>(m.y());
  out.normal_z = static_cast<float>(m.z());
  out.curvature = static_cast<float>(std::min(1.0 / 3.0, std::max(0.0, lambda)));  // Eq. 15
  return true;
}

inline pcl::Normal noNormal() {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  pcl::Normal none;
  none.normal_x = none.normal_y = none.normal_z = none.curvature = kNaN;
  return none;
}

/// Normal and kappa of the points behind moment sums m = (n, sum d, sum d d^T: xx xy xz yy
/// yz zz) of offsets d from any point; false (and no normal) for fewer than 3 points.
template <typename Scalar>
bool surfaceOfMoments(const Scalar* m, pcl::Normal& out) {
  out = noNormal();
  if (!(m[0] >= Scalar(3))) return false;
  const double inv_n = 1.0 / static_cast<double>(m[0]);
  const Eigen::Vector3d mean(m[1] * inv_n, m[2] * inv_n, m[3] * inv_n);
  Eigen::Matrix3d c;  // Eq. 11
  c << m[4] * inv_n, m[5] * inv_n, m[6] * inv_n, m[5] * inv_n, m[7] * inv_n, m[8] * inv_n,
      m[6] * inv_n, m[8] * inv_n, m[9] * inv_n;
  c -= mean * mean.transpose();
  if (surfaceOf(c, out)) return true;
  out = noNormal();
  return false;
}

/// computeAligned's starting point: one NaN normal (count 0) per input point, with the
/// input's width, height and header.
template <typename PointT>
void resetAligned(const pcl::PointCloud<PointT>* input, pcl::PointCloud<pcl::Normal>& normals,
                  std::vector<std::uint32_t>* counts) {
  const std::size_t n = input ? input->size() : 0;
  normals.resize(n);
  std::fill(normals.begin(), normals.end(), noNormal());
  if (input) {
    normals.width = input->width;
    normals.height = input->height;
    normals.header = input->header;
  }
  if (counts) counts->assign(n, 0);
}

/// As resetAligned, for an estimator that writes every one of `written` (sorted, unique)
/// itself: only the points between them are set, half the traffic of a 640x480 frame's
/// 10 MB of normals. Unsorted indices take the full reset.
template <typename PointT>
void resetAlignedBetween(const pcl::PointCloud<PointT>* input,
                         pcl::PointCloud<pcl::Normal>& normals, std::vector<std::uint32_t>* counts,
                         const pcl::Indices* written) {
  if (!input || !written || !std::is_sorted(written->begin(), written->end()) ||
      std::adjacent_find(written->begin(), written->end()) != written->end()) {
    resetAligned(input, normals, counts);
    return;
  }
  const std::size_t n = input->size();
  normals.resize(n);
  if (counts) counts->resize(n);
  normals.width = input->width;
  normals.height = input->height;
  normals.header = input->header;
  const pcl::Normal none = noNormal();
  std::size_t from = 0;
  const auto fillTo = [&](std::size_t to) {
    std::fill(normals.begin() + static_cast<std::ptrdiff_t>(from),
              normals.begin() + static_cast<std::ptrdiff_t>(to), none);
    if (counts)
      std::fill(counts->begin() + static_cast<std::ptrdiff_t>(from),
                counts->begin() + static_cast<std::ptrdiff_t>(to), 0U);
  };
  for (const auto i : *written) {
    if (i < 0 || static_cast<std::size_t>(i) >= n) continue;
    fillTo(static_cast<std::size_t>(i));
    from = static_cast<std::size_t>(i) + 1;
  }
  fillTo(n);
}

}  // namespace surface_detail

}  // namespace pcl_greenseg
