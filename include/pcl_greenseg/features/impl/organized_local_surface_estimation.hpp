#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>

#include <Eigen/Eigenvalues>

#include "pcl_greenseg/common/thread_team.h"
#include "pcl_greenseg/features/impl/surface_input.hpp"
#include "pcl_greenseg/features/organized_local_surface_estimation.h"
#include "pcl_greenseg/features/sphere_tile_grid.h"

namespace pcl_greenseg {

namespace organized_detail {

/// Round half away from zero, as std::llround, inline (libm's call costs more than the
/// rest of a fixed-point conversion).
inline std::int64_t roundToInteger(double x) {
  // Beyond +-2^62 (or NaN) the cast would be undefined: saturate instead.
  constexpr double kLimit = 4.6e18;
  if (!(std::abs(x) < kLimit)) return x > 0.0 ? std::int64_t(kLimit) : -std::int64_t(kLimit);
  // Half away from zero on both sides, which is what lround does; the check cannot see that.
  return x >= 0.0 ? static_cast<std::int64_t>(x + 0.5)    // NOLINT(bugprone-incorrect-roundings)
                  : -static_cast<std::int64_t>(0.5 - x);  // NOLINT(bugprone-incorrect-roundings)
}

/// Squared distance exactly as FLANN's L2 accumulates it for 3-D points (left to right,
/// in float): the organized region growing must draw the kd-tree's r_g boundary bit for bit
/// (SphereTileGrid does the same, four lanes at a time, for the sphere of Eq. 10).
inline float squaredDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const float dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
  float result = 0.0F;
  result += dx * dx;
  result += dy * dy;
  result += dz * dz;
  return result;
}

/// Normal and kappa from a covariance, with LocalSurfaceEstimation's acceptance rule.
/// False when the neighbourhood has no unique normal.
template <typename Scalar>
bool surfaceFromCovariance(const Eigen::Matrix<Scalar, 3, 3>& covariance, pcl::Normal& out,
                           bool closed_form = false) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Scalar, 3, 3>> solver;
  if (closed_form)
    solver.computeDirect(covariance);
  else
    solver.compute(covariance);
  if (solver.info() != Eigen::Success) return false;
  const auto lambda = solver.eigenvalues();  // ascending
  const Scalar trace = lambda.sum();
  if (!(lambda(1) > Scalar(1e-12) * std::max(Scalar(1e-12), lambda(2)) && trace > Scalar(0)))
    return false;
  Eigen::Matrix<Scalar, 3, 1> m = solver.eigenvectors().col(0);  // Eq. 12
  if (m.z() < Scalar(0)) m = -m;
  out.normal_x = static_cast<float>(m.x());
  out.normal_y = static_cast<float>(m.y());
  out.normal_z = static_cast<float>(m.z());
  out.curvature = static_cast<float>(std::max(Scalar(0), lambda(0)) / trace);  // Eq. 15
  return true;
}

}  // namespace organized_detail

template <typename PointT>
OrganizedLocalSurfaceEstimation<PointT>::OrganizedLocalSurfaceEstimation() {
  this->feature_name_ = "OrganizedLocalSurfaceEstimation";
}

template <typename PointT>
bool OrganizedLocalSurfaceEstimation<PointT>::initCompute() {
  if (!pcl::PCLBase<PointT>::initCompute()) return false;
  if (!surface_detail::takeInputAsSurface<PointT>(this->getClassName(), this->input_,
                                                  this->surface_, this->fake_surface_,
                                                  this->search_radius_, &projection_)) {
    this->deinitCompute();
    return false;
  }
  const auto& cloud = *this->input_;
  valid_.assign(cloud.size(), 0);
  surface_detail::forEachSurfacePoint(cloud, surface_indices_,
                                      [&](std::size_t i) { valid_[i] = 1; });
  buildMomentTables();
  grid_.reset(static_cast<int>(cloud.width), static_cast<int>(cloud.height), origin_);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (valid_[i]) grid_.setPoint(i, cloud[i].getVector3fMap());
  grid_.build(threadCount(), &team_);
  NeighbourhoodBracket::Thresholds thresholds;
  thresholds.n_neighbors = decisions_.n_neighbors;
  thresholds.rho_min = decisions_.rho_min;
  thresholds.kappa_max = decisions_.kappa_max;
  thresholds.kappa_noise = decisions_.kappa_noise;
  bracket_ = NeighbourhoodBracket(thresholds);
  camera_normal_ = projection_.cloudToCamera().linear() * plane_.normal;
  half_pixel_u_ = Eigen::Vector3f(0.5F / projection_.fx(), 0.0F, 0.0F);
  half_pixel_v_ = Eigen::Vector3f(0.0F, 0.5F / projection_.fy(), 0.0F);
  n_dot_half_pixel_u_ = camera_normal_.dot(half_pixel_u_);
  n_dot_half_pixel_v_ = camera_normal_.dot(half_pixel_v_);
  return true;
}

template <typename PointT>
std::size_t OrganizedLocalSurfaceEstimation<PointT>::threadCount() const {
  const std::size_t runs = (this->indices_->size() + kPointsPerRun - 1) / kPointsPerRun;
  return teamSize(threads_, runs);
}

template <typename PointT>
void OrganizedLocalSurfaceEstimation<PointT>::buildMomentTables() {
  const auto& cloud = *this->input_;
  const std::size_t width = cloud.width, height = cloud.height;
  origin_ = projection_.cloudToCamera().inverse().translation();
  const std::size_t threads = std::min(threadCount(), height);

  // Fixed point: exact integer sums. The unit is 0.1 mm unless the extent of the points
  // would let sum(p p^T) overflow 63 bits, then coarser. Integer sums do not depend on
  // their order, so bands of rows can be summed on threads and joined: the same table.
  std::vector<float>& extents = band_extent_;
  std::vector<std::size_t>& counts = band_count_;
  extents.assign(threads, 1e-3F);
  counts.assign(threads, 0);
  const auto band = [height, threads](std::size_t t) { return height * t / threads; };
  team_.run(threads, [&](std::size_t t) {
    for (std::size_t i = band(t) * width; i < band(t + 1) * width; ++i) {
      if (!valid_[i]) continue;
      extents[t] =
          std::max(extents[t], (cloud[i].getVector3fMap() - origin_).cwiseAbs().maxCoeff());
      ++counts[t];
    }
  });
  const float extent = *std::max_element(extents.begin(), extents.end());
  std::size_t count = 0;
  for (const auto c : counts) count += c;
  const double limit = std::sqrt(4.0e18 / static_cast<double>(std::max<std::size_t>(count, 1)));
  scale_ = std::min(1e4, limit / static_cast<double>(extent));
  inv_scale2_ = 1.0 / (scale_ * scale_);

  const std::size_t stride = (width + 1) * kChannels;
  moments_.resize((height + 1) * stride);
  std::fill(moments_.begin(), moments_.begin() + static_cast<std::ptrdiff_t>(stride), 0);
  // Each band as if the image began at its first row (table row 0, all zeros, above it).
  team_.run(threads, [&](std::size_t t) {
    for (std::size_t v = band(t); v < band(t + 1); ++v) {
      std::int64_t row[kChannels] = {};
      const std::int64_t* above = moments_.data() + (v == band(t) ? 0 : v * stride);
      std::int64_t* here = moments_.data() + (v + 1) * stride;
      for (int c = 0; c < kChannels; ++c) here[c] = 0;
      for (std::size_t u = 0; u < width; ++u) {
        const std::size_t i = v * width + u;
        if (valid_[i]) {
          const Eigen::Vector3f q = cloud[i].getVector3fMap() - origin_;
          const std::int64_t x = organized_detail::roundToInteger(q.x() * scale_),
                             y = organized_detail::roundToInteger(q.y() * scale_),
                             z = organized_detail::roundToInteger(q.z() * scale_);
          row[0] += 1, row[1] += x, row[2] += y, row[3] += z;
          row[4] += x * x, row[5] += x * y, row[6] += x * z;
          row[7] += y * y, row[8] += y * z, row[9] += z * z;
        }
        const std::size_t at = (u + 1) * kChannels;
        for (int c = 0; c < kChannels; ++c) here[at + c] = above[at + c] + row[c];
      }
    }
  });
  if (threads == 1) return;
  // Then every later band gets the sums of the bands above it: the last rows so far, summed.
  std::vector<std::int64_t>& offsets = band_offsets_;
  offsets.assign(threads * stride, 0);
  for (std::size_t t = 1; t < threads; ++t) {
    const std::int64_t* last = moments_.data() + band(t) * stride;  // band t - 1's last row
    for (std::size_t k = 0; k < stride; ++k)
      offsets[t * stride + k] = offsets[(t - 1) * stride + k] + last[k];
  }
  const std::size_t first = band(1), rows = height - first;
  team_.run(threads, [&](std::size_t t) {
    for (std::size_t v = first + rows * t / threads; v < first + rows * (t + 1) / threads; ++v) {
      std::size_t owner = 1;
      while (band(owner + 1) <= v) ++owner;
      const std::int64_t* offset = offsets.data() + owner * stride;
      std::int64_t* here = moments_.data() + (v + 1) * stride;
      for (std::size_t k = 0; k < stride; ++k) here[k] += offset[k];
    }
  });
}

template <typename PointT>
void OrganizedLocalSurfaceEstimation<PointT>::boxSums(int u0, int v0, int u1, int v1,
                                                      std::int64_t* sums) const {
  const std::size_t stride = (static_cast<std::size_t>(this->input_->width) + 1) * kChannels;
  const std::int64_t* t00 = moments_.data() + v0 * stride + u0 * kChannels;
  const std::int64_t* t01 = moments_.data() + v0 * stride + (u1 + 1) * kChannels;
  const std::int64_t* t10 = moments_.data() + (v1 + 1) * stride + u0 * kChannels;
  const std::int64_t* t11 = moments_.data() + (v1 + 1) * stride + (u1 + 1) * kChannels;
  for (int c = 0; c < kChannels; ++c) sums[c] = t11[c] - t01[c] - t10[c] + t00[c];
}

template <typename PointT>
Eigen::Matrix3d OrganizedLocalSurfaceEstimation<PointT>::scaledCovariance(const std::int64_t* s) {
  // n^2 C = n S_ab - S_a S_b in double. A box's sums are exact integers below 2^53, and the
  // products' rounding (1e-16 of n^2 |q|^2) stays below 1e-8 of n^2 C even for a 1 mm
  // noise floor at 3 m: far inside the margins of the box estimate.
  const double n = static_cast<double>(s[0]);
  const double x = static_cast<double>(s[1]), y = static_cast<double>(s[2]),
               z = static_cast<double>(s[3]);
  Eigen::Matrix3d c;
  c(0, 0) = n * static_cast<double>(s[4]) - x * x;
  c(0, 1) = n * static_cast<double>(s[5]) - x * y;
  c(0, 2) = n * static_cast<double>(s[6]) - x * z;
  c(1, 1) = n * static_cast<double>(s[7]) - y * y;
  c(1, 2) = n * static_cast<double>(s[8]) - y * z;
  c(2, 2) = n * static_cast<double>(s[9]) - z * z;
  c(1, 0) = c(0, 1), c(2, 0) = c(0, 2), c(2, 1) = c(1, 2);
  return c;
}

template <typename PointT>
bool OrganizedLocalSurfaceEstimation<PointT>::floorSurface(const Eigen::Matrix3d& unit_trace,
                                                           pcl::Normal& out) const {
  // adj(C) n = det(C) C^-1 n: the plane normal with C's smallest eigen direction amplified
  // by lambda_1 lambda_2 / (lambda_0 lambda_k), so on a floor (lambda_0 << lambda_1) one
  // step leaves an angle error of lambda_0 / lambda_1 times the plane's tilt. The adjugate
  // stays defined when lambda_0 = 0.
  const Eigen::Vector3d n = plane_.normal.template cast<double>();
  const Eigen::Matrix3d& a = unit_trace;
  Eigen::Matrix3d adjugate;
  adjugate(0, 0) = a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1);
  adjugate(0, 1) = a(0, 2) * a(2, 1) - a(0, 1) * a(2, 2);
  adjugate(0, 2) = a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1);
  adjugate(1, 1) = a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0);
  adjugate(1, 2) = a(0, 2) * a(1, 0) - a(0, 0) * a(1, 2);
  adjugate(2, 2) = a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0);
  adjugate(1, 0) = adjugate(0, 1), adjugate(2, 0) = adjugate(0, 2), adjugate(2, 1) = adjugate(1, 2);
  Eigen::Vector3d m = adjugate * n;
  const double length = m.norm();
  if (!(length > 1e-9)) return false;  // a line or a wall: the eigen solver decides
  m *= 1.0 / length;
  if (m.z() < 0.0) m = -m;
  const double kappa = std::max(0.0, m.dot(a * m));  // Rayleigh quotient: lambda_0 to O(angle^2)
  const double rho = std::abs(m.dot(n));
  // Only a clear candidate is taken; anything else goes to the eigen solver and the margins.
  if (!(rho >= decisions_.rho_min + margins_.rho &&
        kappa <= decisions_.kappa_max * (1.0 - margins_.kappa)))
    return false;
  out.normal_x = static_cast<float>(m.x());
  out.normal_y = static_cast<float>(m.y());
  out.normal_z = static_cast<float>(m.z());
  out.curvature = static_cast<float>(kappa);
  return true;
}

template <typename PointT>
bool OrganizedLocalSurfaceEstimation<PointT>::estimateBox(pcl::index_t i, pcl::Normal& out,
                                                          int& count) const {
  const auto& cloud = *this->input_;
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  const int u = i % width, v = i / width;
  const float r = static_cast<float>(this->search_radius_);
  const Eigen::Vector3f p = cloud[i].getVector3fMap();
  const Eigen::Vector3f pc = projection_.toCamera(p);
  if (!(pc.z() > r)) return false;

  // The disk of radius r on the surface through p parallel to the ground plane, seen in the
  // image: the pixel Jacobian of that plane at p (ray-plane intersections half a pixel apart).
  // Divisions are the box estimate's latency: each appears once, as a reciprocal.
  const Eigen::Vector3f& n = camera_normal_;
  const float inv_z = 1.0F / pc.z();
  const Eigen::Vector3f ray = pc * inv_z;
  const float n_dot_p = n.dot(pc), n_dot_ray = n.dot(ray);
  const float min_cos = margins_.min_cos_incidence;
  if (!(n_dot_ray * n_dot_ray >= min_cos * min_cos * ray.squaredNorm())) return false;
  // The ray half a pixel either side, ray +- e, meets the plane at (ray +- e) k+-, with
  // k+- = n.p / (n.ray +- n.e): the difference is ray (k+ - k-) + e (k+ + k-), where
  // k+ - k- = -2 (n.e) q and k+ + k- = 2 (n.ray) q for q = n.p / ((n.ray)^2 - (n.e)^2).
  const auto across = [&](const Eigen::Vector3f& e, float n_dot_e) {
    const float q = n_dot_p / (n_dot_ray * n_dot_ray - n_dot_e * n_dot_e);
    return Eigen::Vector3f(ray * (-2.0F * n_dot_e * q) + e * (2.0F * n_dot_ray * q));
  };
  const Eigen::Vector3f ju = across(half_pixel_u_, n_dot_half_pixel_u_);
  const Eigen::Vector3f jv = across(half_pixel_v_, n_dot_half_pixel_v_);
  const double g11 = ju.squaredNorm(), g12 = ju.dot(jv), g22 = jv.squaredNorm();
  const double det = g11 * g22 - g12 * g12;
  if (!(det > 0.0)) return false;
  const double inv_det = 1.0 / det;
  // Image covariance of the ellipse: (r^2 / 4) (J^T J)^-1; a box of half width A has A(A+1)/3.
  const double quarter_r2 = 0.25 * static_cast<double>(r) * r;
  const auto halfWidth = [](double variance) {
    // At most a million pixels: the box is clamped to the image anyway.
    const double half = std::min(1e6, 0.5 * (std::sqrt(1.0 + 12.0 * variance) - 1.0));
    return std::max(1, static_cast<int>(organized_detail::roundToInteger(half)));
  };
  const int a = halfWidth(quarter_r2 * g22 * inv_det), b = halfWidth(quarter_r2 * g11 * inv_det);
  const int u0 = std::max(0, u - a), u1 = std::min(width - 1, u + a);
  const int v0 = std::max(0, v - b), v1 = std::min(height - 1, v + b);

  std::int64_t s[kChannels];
  boxSums(u0, v0, u1, v1, s);
  const std::int64_t box_n = s[0];
  if (box_n < 3) return false;

  constexpr double kPi = 3.14159265358979323846;
  const double ellipse_area = kPi * quarter_r2 * 4.0 * std::sqrt(inv_det);
  const double box_area = static_cast<double>(2 * a + 1) * (2 * b + 1);
  const double count_estimate = static_cast<double>(box_n) * ellipse_area / box_area;
  if (count_estimate < margins_.neighbours * neededAt(p)) return false;

  const Eigen::Matrix3d c = scaledCovariance(s);  // n^2 C, Eq. 11
  const double trace = c.trace();
  if (!(trace > 0.0)) return false;
  const Eigen::Matrix3d unit_trace = c * (1.0 / trace);
  // A clear floor needs no eigen solver: one inverse iteration from the plane normal.
  // Closed-form eigen decomposition otherwise: the box answer is an estimate with margins.
  if (!floorSurface(unit_trace, out) && !organized_detail::surfaceFromCovariance(
                                            Eigen::Matrix3f(unit_trace.cast<float>()), out, true))
    return false;

  // Points of the box far outside the sphere (a depth discontinuity: a table edge over the
  // floor) raise the in-plane spread about p above the disk's; the box moments on the plane
  // give A(A+1)/3 |J_u|^2 + B(B+1)/3 |J_v|^2. Off-plane noise (far Kinect depth terraces)
  // is taken out: it is kappa's business, bounded below.
  // sum |q - p|^2 in fixed-point units, p unrounded: the terms are ~1e12, the result ~1e8.
  const Eigen::Vector3d pq = (p - origin_).template cast<double>() * scale_;
  const double sum_sq =
      static_cast<double>(s[4]) + static_cast<double>(s[7]) + static_cast<double>(s[9]) -
      2.0 * (pq.x() * static_cast<double>(s[1]) + pq.y() * static_cast<double>(s[2]) +
             pq.z() * static_cast<double>(s[3])) +
      static_cast<double>(box_n) * pq.squaredNorm();
  const double inv_n = 1.0 / static_cast<double>(box_n);
  const double msd = sum_sq * inv_n * inv_scale2_;
  const double box_trace = trace * inv_n * inv_n * inv_scale2_;
  const double in_plane = msd - box_trace * out.curvature;
  constexpr double kThird = 1.0 / 3.0;
  const double disk_msd = (a * (a + 1) * g11 + b * (b + 1) * g22) * kThird;
  if (!(in_plane <= margins_.spread * disk_msd)) return false;

  // Certified only if no threshold lies within its margin of the box answer. A few points
  // of another surface inside the box (an edge in front or behind) raise kappa and tilt
  // the normal a little, never the other way: so a box "candidate" is trusted, a box
  // rejection only when the normal is far off the plane's (a wall, the side of an object).
  const float rho = std::abs(out.normal_x * plane_.normal.x() + out.normal_y * plane_.normal.y() +
                             out.normal_z * plane_.normal.z());
  const float kappa = out.curvature;
  const float dk = margins_.kappa;
  const bool candidate = rho >= decisions_.rho_min && kappa <= decisions_.kappa_max;
  if (candidate) {
    if (rho < decisions_.rho_min + margins_.rho || kappa > decisions_.kappa_max * (1.0F - dk))
      return false;
    const RaisedRule& raised = decisions_.raised;  // clear of its thresholds by the same margins
    if (raisedAt(p) && (std::abs(rho - raised.rho_min) < margins_.rho ||
                        std::abs(kappa - raised.kappa) < dk * raised.kappa))
      return false;
    // What the box may have missed: the sphere lies inside the conservative window, so its
    // energy off the box plane, sum (m^T (q - c))^2, is at most the window's. That bounds
    // the sphere's lambda_min, hence kappa: another surface anywhere within r shows here.
    int half_u = 0, half_v = 0;
    projection_.windowInCamera(pc, r, half_u, half_v);
    std::int64_t w[kChannels];
    boxSums(std::max(0, u - half_u), std::max(0, v - half_v), std::min(width - 1, u + half_u),
            std::min(height - 1, v + half_v), w);
    // The window's energy about its own mean along m, n_w^2 m^T C_w m = n_w m^T S_2 m -
    // (m^T S_1)^2, plus n_w times the squared offset of its mean from the box's along m.
    const Eigen::Vector3d m(out.normal_x, out.normal_y, out.normal_z);
    const double nw = static_cast<double>(w[0]);
    const double m_s1 = m.x() * static_cast<double>(w[1]) + m.y() * static_cast<double>(w[2]) +
                        m.z() * static_cast<double>(w[3]);
    const double m_s2_m =
        m.x() * m.x() * static_cast<double>(w[4]) + m.y() * m.y() * static_cast<double>(w[7]) +
        m.z() * m.z() * static_cast<double>(w[9]) +
        2.0 *
            (m.x() * m.y() * static_cast<double>(w[5]) + m.x() * m.z() * static_cast<double>(w[6]) +
             m.y() * m.z() * static_cast<double>(w[8]));
    const double inv_nw = 1.0 / nw;
    const double m_offset =
        m_s1 * inv_nw - (m.x() * static_cast<double>(s[1]) + m.y() * static_cast<double>(s[2]) +
                         m.z() * static_cast<double>(s[3])) *
                            inv_n;
    const double off_plane =
        ((nw * m_s2_m - m_s1 * m_s1) * inv_nw + nw * m_offset * m_offset) * inv_scale2_;
    const double kappa_limit = decisions_.kappa_max * margins_.kappa_bound;
    // Another surface may lie within r: the bracket of the tiles decides.
    if (!(off_plane <= kappa_limit * count_estimate * box_trace)) return false;
  } else {
    // A rejection must not come from points outside the sphere: their spread gives them away.
    if (!(rho <= decisions_.rho_min - margins_.rho_reject) ||
        !(in_plane <= margins_.reject_spread * disk_msd) ||
        std::abs(kappa - decisions_.kappa_noise) < dk * decisions_.kappa_noise)
      return false;
  }
  count = static_cast<int>(organized_detail::roundToInteger(count_estimate));
  return true;
}

template <typename PointT>
void OrganizedLocalSurfaceEstimation<PointT>::exactSurface(const double* sums, pcl::Normal& out,
                                                           int& count, int needed) const {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  out.normal_x = out.normal_y = out.normal_z = out.curvature = kNaN;
  count = static_cast<int>(std::lround(sums[0]));
  if (count < needed || count < 3) return;
  // Eq. 11: C = E[d d^T] - E[d] E[d]^T about p.
  const double inv_n = 1.0 / sums[0];
  const Eigen::Vector3d mean(sums[1] * inv_n, sums[2] * inv_n, sums[3] * inv_n);
  Eigen::Matrix3d covariance;
  covariance << sums[4], sums[5], sums[6], sums[5], sums[7], sums[8], sums[6], sums[8], sums[9];
  covariance = covariance * inv_n - mean * mean.transpose();
  organized_detail::surfaceFromCovariance(covariance, out, true);
}

template <typename PointT>
template <typename Write>
void OrganizedLocalSurfaceEstimation<PointT>::estimateBoxes(
    std::size_t begin, std::size_t end, std::vector<std::pair<pcl::index_t, std::size_t>>& pending,
    Write& write) const {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  const auto& cloud = *this->input_;
  const auto& indices = *this->indices_;
  pending.clear();
  for (std::size_t k = begin; k < end; ++k) {
    const pcl::index_t i = indices[k];
    pcl::Normal out;
    out.normal_x = out.normal_y = out.normal_z = out.curvature = kNaN;
    int count = 0;
    if (!cloud[i].getVector3fMap().allFinite() || (!exact_only_ && estimateBox(i, out, count)))
      write(k, i, out, count);
    else
      pending.emplace_back(i, k);
  }
}

template <typename PointT>
template <typename Write>
void OrganizedLocalSurfaceEstimation<PointT>::estimateAll(Write write) {
  const auto& cloud = *this->input_;
  const std::size_t n = this->indices_->size();
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  exact_count_ = 0;
  // Every point's answer depends on nothing computed for another, so runs of points (their
  // open points joined in order) and of tiles can go to threads without changing a bit.
  const std::size_t runs = (n + kPointsPerRun - 1) / kPointsPerRun;
  const std::size_t threads = threadCount();
  if (scratches_.size() < threads) scratches_.resize(threads);

  // The box estimate first; what it leaves open waits for its image tile's group. Threads
  // take runs of points as they come (the cost of a point varies across the image); each
  // run keeps its open points, and the runs are joined in order.
  if (threads == 1) {
    estimateBoxes(0, n, pending_, write);
  } else {
    if (run_pending_.size() < runs) run_pending_.resize(runs);
    std::atomic<std::size_t> next{0};
    team_.run(threads, [&](std::size_t) {
      for (std::size_t run = next++; run < runs; run = next++)
        estimateBoxes(run * kPointsPerRun, std::min(n, (run + 1) * kPointsPerRun),
                      run_pending_[run], write);
    });
    pending_.clear();
    for (std::size_t run = 0; run < runs; ++run)
      pending_.insert(pending_.end(), run_pending_[run].begin(), run_pending_[run].end());
  }
  const int tiles_across = (width + SphereTileGrid::kTile - 1) / SphereTileGrid::kTile;
  const int tiles_down = (height + SphereTileGrid::kTile - 1) / SphereTileGrid::kTile;
  const auto tileOf = [&](pcl::index_t i) {
    return (i / width) / SphereTileGrid::kTile * tiles_across + (i % width) / SphereTileGrid::kTile;
  };
  // Counting sort by tile: O(n), no comparisons, stable (raster order inside a tile).
  tile_starts_.assign(static_cast<std::size_t>(tiles_across) * tiles_down + 1, 0);
  for (const auto& entry : pending_) ++tile_starts_[tileOf(entry.first) + 1];
  for (std::size_t t = 1; t < tile_starts_.size(); ++t) tile_starts_[t] += tile_starts_[t - 1];
  grouped_.resize(pending_.size());
  tile_fill_.assign(tile_starts_.begin(), tile_starts_.end() - 1);
  for (const auto& entry : pending_) grouped_[tile_fill_[tileOf(entry.first)]++] = entry;

  const std::size_t tiles = tile_starts_.size() - 1;
  if (threads == 1) {
    for (std::size_t t = 0; t < tiles; ++t) settleTile(t, scratches_[0], exact_count_, write);
    return;
  }
  // The open points cluster (near objects): tiles are dealt in small runs, not in shares.
  constexpr std::size_t kTilesPerRun = 16;
  std::atomic<std::size_t> next_run{0};
  thread_exact_.assign(threads, 0);
  team_.run(threads, [&](std::size_t thread) {
    for (std::size_t run = next_run++; run * kTilesPerRun < tiles; run = next_run++)
      for (std::size_t t = run * kTilesPerRun; t < std::min(tiles, (run + 1) * kTilesPerRun); ++t)
        settleTile(t, scratches_[thread], thread_exact_[thread], write);
  });
  for (const auto count : thread_exact_) exact_count_ += count;
  // Which thread meets the largest window changes from frame to frame: every scratch gets
  // the room of the largest so far, in the frame that met it, so a stream stops allocating
  // once it has.
  for (std::size_t t = 1; t < threads; ++t) scratches_[0].reserveLike(scratches_[t]);
  for (std::size_t t = 1; t < threads; ++t) scratches_[t].reserveLike(scratches_[0]);
}

template <typename PointT>
template <typename Write>
void OrganizedLocalSurfaceEstimation<PointT>::settleTile(std::size_t t,
                                                         SphereTileGrid::Scratch& scratch,
                                                         std::size_t& exact, Write& write) {
  const std::size_t begin = tile_starts_[t], end = tile_starts_[t + 1];
  if (begin == end) return;
  const auto& cloud = *this->input_;
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  const float r = static_cast<float>(this->search_radius_), r2 = r * r;
  // The group's box and the union of its points' conservative windows.
  Eigen::Vector3f lo = cloud[grouped_[begin].first].getVector3fMap(), hi = lo;
  int u0 = width, v0 = height, u1 = -1, v1 = -1;
  for (std::size_t g = begin; g < end; ++g) {
    const pcl::index_t i = grouped_[g].first;
    const Eigen::Vector3f p = cloud[i].getVector3fMap();
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    int half_u = 0, half_v = 0;
    projection_.window(p, r, half_u, half_v);
    const int u = i % width, v = i / width;
    u0 = std::min(u0, std::max(0, u - std::min(half_u, width)));
    u1 = std::max(u1, std::min(width - 1, u + half_u));
    v0 = std::min(v0, std::max(0, v - std::min(half_v, height)));
    v1 = std::max(v1, std::min(height - 1, v + half_v));
  }
  grid_.classifyGroup(scratch, lo, hi, r2, u0, v0, u1, v1);

  // One verdict for the whole group when its bracket settles every point's label.
  if (!exact_only_ && end - begin > 1) {
    NeighbourhoodBracket::Moments inner = {}, outer = {};
    grid_.groupBracket(scratch, lo, inner, outer);
    if (settleFromBracket(inner, outer, begin, end, write)) return;
  }
  // Failing that, the tile's 2 x 2 quarters: one classification of the open quads against
  // a quarter's box settles up to four points. The group is ordered by quarter for it.
  constexpr int kQuarterSide = SphereTileGrid::kTile / 2;
  const auto quarterOf = [width](pcl::index_t i) {
    return (i / width) % SphereTileGrid::kTile / kQuarterSide * 2 +
           (i % width) % SphereTileGrid::kTile / kQuarterSide;
  };
  std::size_t quarter_end[4] = {};
  std::pair<pcl::index_t, std::size_t> by_quarter[4][kQuarterSide * kQuarterSide];
  for (std::size_t g = begin; g < end; ++g) {
    const int q = quarterOf(grouped_[g].first);
    by_quarter[q][quarter_end[q]++] = grouped_[g];
  }
  std::size_t g = begin;
  for (int q = 0; q < 4; ++q)
    for (std::size_t k = 0; k < quarter_end[q]; ++k) grouped_[g++] = by_quarter[q][k];
  std::size_t quarter_begin = begin;
  for (int q = 0; q < 4; ++q) {
    const std::size_t quarter_last = quarter_begin + quarter_end[q];
    if (!exact_only_ && quarter_end[q] > 1 && quarter_end[q] < end - begin) {
      Eigen::Vector3f quarter_lo = cloud[grouped_[quarter_begin].first].getVector3fMap();
      Eigen::Vector3f quarter_hi = quarter_lo;
      for (std::size_t k = quarter_begin + 1; k < quarter_last; ++k) {
        const Eigen::Vector3f p = cloud[grouped_[k].first].getVector3fMap();
        quarter_lo = quarter_lo.cwiseMin(p), quarter_hi = quarter_hi.cwiseMax(p);
      }
      NeighbourhoodBracket::Moments inner = {}, outer = {};
      grid_.boxBracket(scratch, quarter_lo, quarter_hi, r2, inner, outer);
      if (settleFromBracket(inner, outer, quarter_begin, quarter_last, write)) {
        quarter_begin = quarter_last;
        continue;
      }
    }
    for (; quarter_begin < quarter_last; ++quarter_begin)
      estimatePoint(grouped_[quarter_begin], scratch, exact, write);
  }
}

template <typename PointT>
template <typename Write>
bool OrganizedLocalSurfaceEstimation<PointT>::settleFromBracket(
    const NeighbourhoodBracket::Moments& inner, const NeighbourhoodBracket::Moments& outer,
    std::size_t begin, std::size_t end, Write& write) const {
  pcl::Normal out;
  int count = 0;
  int needed_low = decisions_.n_neighbors, needed_high = decisions_.n_neighbors;
  bool raised = false;  // some point of the group is filtered by the raised rule too
  if (decisions_.raised.on())
    for (std::size_t g = begin; g < end && !raised; ++g)
      raised = raisedAt((*this->input_)[grouped_[g].first].getVector3fMap());
  if (decisions_.density_fill > 0.0F) {
    needed_low = std::numeric_limits<int>::max(), needed_high = 0;
    for (std::size_t g = begin; g < end; ++g) {
      const int needed = neededAt((*this->input_)[grouped_[g].first].getVector3fMap());
      needed_low = std::min(needed_low, needed), needed_high = std::max(needed_high, needed);
    }
  }
  if (bracket_.decide(inner, outer, plane_.normal.template cast<double>(), out, count, needed_low,
                      needed_high, raised ? &decisions_.raised : nullptr) ==
      NeighbourhoodBracket::Verdict::kUncertain)
    return false;
  for (std::size_t g = begin; g < end; ++g)
    write(grouped_[g].second, grouped_[g].first, out, count);
  return true;
}

template <typename PointT>
template <typename Write>
void OrganizedLocalSurfaceEstimation<PointT>::estimatePoint(
    const std::pair<pcl::index_t, std::size_t>& entry, SphereTileGrid::Scratch& scratch,
    std::size_t& exact, Write& write) const {
  const pcl::index_t i = entry.first;
  const float r = static_cast<float>(this->search_radius_), r2 = r * r;
  const Eigen::Vector3f p = (*this->input_)[i].getVector3fMap();
  pcl::Normal out;
  int count = 0;
  // The point's own bracket of tiles and quads, then the sphere exactly.
  double sums[SphereTileGrid::kChannels] = {}, outer[SphereTileGrid::kChannels] = {};
  grid_.pointBracket(scratch, p, r2, sums, outer);
  const int needed = neededAt(p);
  if (exact_only_ || bracket_.decide(sums, outer, plane_.normal.template cast<double>(), out, count,
                                     needed, needed, raisedAt(p) ? &decisions_.raised : nullptr) ==
                         NeighbourhoodBracket::Verdict::kUncertain) {
    // Eq. 10: the kd-tree's sphere, exactly: the straddling quads point by point.
    grid_.addStraddlingPoints(scratch, p, r2, sums);
    exactSurface(sums, out, count, needed);
    ++exact;
  }
  write(entry.second, i, out, count);
}

template <typename PointT>
void OrganizedLocalSurfaceEstimation<PointT>::computeFeature(PointCloudOut& output) {
  neighbour_counts_.resize(this->indices_->size());
  estimateAll([&](std::size_t k, pcl::index_t, const pcl::Normal& normal, int count) {
    output[k] = normal;
    neighbour_counts_[k] = count;
  });
}

template <typename PointT>
void OrganizedLocalSurfaceEstimation<PointT>::computeAligned(pcl::PointCloud<pcl::Normal>& normals,
                                                             std::vector<std::uint32_t>* counts) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  pcl::Normal none;
  none.normal_x = none.normal_y = none.normal_z = none.curvature = kNaN;
  const std::size_t n = this->input_ ? this->input_->size() : 0;
  normals.resize(n);
  std::fill(normals.begin(), normals.end(), none);
  if (this->input_) {
    normals.width = this->input_->width;
    normals.height = this->input_->height;
    normals.header = this->input_->header;
  }
  if (counts) counts->assign(n, 0);
  exact_count_ = 0;
  neighbour_counts_.clear();
  if (!initCompute()) return;
  // Written in place: no per-index output cloud to allocate and scatter.
  estimateAll([&](std::size_t, pcl::index_t i, const pcl::Normal& normal, int count) {
    normals[i] = normal;
    if (counts) (*counts)[i] = static_cast<std::uint32_t>(count);
  });
  this->deinitCompute();
}

}  // namespace pcl_greenseg
