#pragma once

#include <cmath>
#include <cstddef>

#include <pcl/ModelCoefficients.h>
#include <pcl/point_cloud.h>
#include <pcl/types.h>
#include <Eigen/Core>

namespace pcl_greenseg {

/// The plane n^T p + d = 0 of Eq. 3 with unit normal oriented up (n_z >= 0).
struct GroundPlane {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float d = 0.0F;

  /// delta_i of Eq. 5.
  float signedDistance(const Eigen::Vector3f& p) const { return normal.dot(p) + d; }

  /// theta = arccos(n_z) of Eq. 6, in degrees.
  double inclineDegrees() const;

  pcl::ModelCoefficients toCoefficients() const;
  /// False unless there are 4 finite values with a non-zero normal.
  static bool fromCoefficients(const pcl::ModelCoefficients& coefficients, GroundPlane& plane);
};

/// Eq. 7: the least-squares plane of the indexed points — normal = eigenvector of the
/// smallest eigenvalue of their covariance, d = -n^T centroid — oriented up. Accumulates in
/// double and centres before the outer products. False if fewer than 3 points or they are
/// collinear/identical (no unique plane). `sum`, when given, is the points' sum as
/// planeInliers returns it (the centroid pass is then skipped; the plane is the same).
template <typename PointT>
bool fitPlaneLeastSquares(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& indices,
                          GroundPlane& plane, const Eigen::Vector3d* sum = nullptr);

/// Indices (a subset of `indices`) with |delta| <= tolerance; `sum`, when given, receives
/// the inliers' sum in double, accumulated as fitPlaneLeastSquares accumulates its centroid.
template <typename PointT>
void planeInliers(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& indices,
                  const GroundPlane& plane, float tolerance, pcl::Indices& inliers,
                  Eigen::Vector3d* sum = nullptr);

/// RANSAC's score of a hypothesis: how many of the n points (planar arrays) lie within
/// `tolerance` of the plane, |n_x x + n_y y + n_z z + d| <= tolerance. Exact whenever it
/// exceeds `to_beat`; otherwise some count <= to_beat, returned as soon as the points left
/// could no longer lift it above (a hypothesis that cannot win is not scored to the end).
std::size_t countInliersAbove(const float* xs, const float* ys, const float* zs, std::size_t n,
                              const GroundPlane& plane, float tolerance, std::size_t to_beat);

}  // namespace pcl_greenseg
