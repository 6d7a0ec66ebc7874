#include "pcl_greenseg/segmentation/impl/ground_plane.hpp"

#include <algorithm>
#include <cstdint>

#include <pcl/point_types.h>

namespace pcl_greenseg {

double GroundPlane::inclineDegrees() const {
  const double nz = std::clamp(static_cast<double>(normal.z()), -1.0, 1.0);
  return std::acos(std::abs(nz)) * 180.0 / M_PI;
}

pcl::ModelCoefficients GroundPlane::toCoefficients() const {
  pcl::ModelCoefficients coefficients;
  coefficients.values = {normal.x(), normal.y(), normal.z(), d};
  return coefficients;
}

bool GroundPlane::fromCoefficients(const pcl::ModelCoefficients& coefficients, GroundPlane& plane) {
  if (coefficients.values.size() != 4) return false;
  Eigen::Vector3f n(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  float d = coefficients.values[3];
  const float norm = n.norm();
  if (!std::isfinite(norm) || !std::isfinite(d) || norm <= 0.0F) return false;
  n /= norm;
  d /= norm;
  if (n.z() < 0.0F) {
    n = -n;
    d = -d;
  }
  plane.normal = n;
  plane.d = d;
  return true;
}

// Built for AVX2 as well (chosen at load time, as SphereRowMoments::addRuns): eight points a
// step. AVX2 alone, without FMA, so the products round as on the baseline build and the
// count is the same.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
std::size_t
countInliersAbove(const float* xs, const float* ys, const float* zs, std::size_t n,
                  const GroundPlane& plane, float tolerance, std::size_t to_beat) {
  // Blocks long enough for the branch-free inner loop to vectorise, short enough to stop
  // early: most hypotheses are lost after a fraction of the points. A block's count is
  // 32-bit, the width of its lanes.
  constexpr std::size_t kBlock = 2048;
  const float nx = plane.normal.x(), ny = plane.normal.y(), nz = plane.normal.z(), d = plane.d;
  std::size_t count = 0;
  for (std::size_t begin = 0; begin < n; begin += kBlock) {
    if (count + (n - begin) <= to_beat) return count;
    const auto size = static_cast<std::uint32_t>(std::min(kBlock, n - begin));
    const float* x = xs + begin;
    const float* y = ys + begin;
    const float* z = zs + begin;
    std::uint32_t block = 0;
    for (std::uint32_t k = 0; k < size; ++k)
      block += std::abs(nx * x[k] + ny * y[k] + nz * z[k] + d) <= tolerance ? 1U : 0U;
    count += block;
  }
  return count;
}

template bool fitPlaneLeastSquares<pcl::PointXYZL>(const pcl::PointCloud<pcl::PointXYZL>&,
                                                   const pcl::Indices&, GroundPlane&,
                                                   const Eigen::Vector3d*);
template bool fitPlaneLeastSquares<pcl::PointXYZRGBL>(const pcl::PointCloud<pcl::PointXYZRGBL>&,
                                                      const pcl::Indices&, GroundPlane&,
                                                      const Eigen::Vector3d*);
template void planeInliers<pcl::PointXYZL>(const pcl::PointCloud<pcl::PointXYZL>&,
                                           const pcl::Indices&, const GroundPlane&, float,
                                           pcl::Indices&, Eigen::Vector3d*);
template void planeInliers<pcl::PointXYZRGBL>(const pcl::PointCloud<pcl::PointXYZRGBL>&,
                                              const pcl::Indices&, const GroundPlane&, float,
                                              pcl::Indices&, Eigen::Vector3d*);

}  // namespace pcl_greenseg
