#pragma once

#include <Eigen/Eigenvalues>

#include "pcl_greenseg/segmentation/ground_plane.h"

namespace pcl_greenseg {

template <typename PointT>
bool fitPlaneLeastSquares(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& indices,
                          GroundPlane& plane, const Eigen::Vector3d* sum) {
  if (indices.size() < 3) return false;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  if (sum)
    centroid = *sum;
  else
    for (const auto i : indices) centroid += cloud[i].getVector3fMap().template cast<double>();
  centroid /= static_cast<double>(indices.size());
  // The six distinct entries only: each is summed in the same order as a full q q^T would
  // be, so the plane is the same bit for bit, at two thirds of the work.
  double xx = 0.0, xy = 0.0, xz = 0.0, yy = 0.0, yz = 0.0, zz = 0.0;
  for (const auto i : indices) {
    const Eigen::Vector3d q = cloud[i].getVector3fMap().template cast<double>() - centroid;
    xx += q.x() * q.x(), xy += q.x() * q.y(), xz += q.x() * q.z();
    yy += q.y() * q.y(), yz += q.y() * q.z(), zz += q.z() * q.z();
  }
  Eigen::Matrix3d covariance;
  covariance << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  covariance /= static_cast<double>(indices.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  if (solver.info() != Eigen::Success) return false;
  const Eigen::Vector3d& eigenvalues = solver.eigenvalues();  // ascending
  // A unique plane needs two independent in-plane directions.
  if (!(eigenvalues(1) > 1e-12 * std::max(1.0, eigenvalues(2)))) return false;
  Eigen::Vector3d normal = solver.eigenvectors().col(0).normalized();
  if (normal.z() < 0.0) normal = -normal;
  plane.normal = normal.cast<float>();
  plane.d = static_cast<float>(-normal.dot(centroid));
  return true;
}

template <typename PointT>
void planeInliers(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& indices,
                  const GroundPlane& plane, float tolerance, pcl::Indices& inliers,
                  Eigen::Vector3d* sum) {
  // Branch-free: every index is written, the count advances only for an inlier, and an
  // outlier adds 0.0 to the sum (x + 0.0 == x, so the sum is the inliers' sum bit for bit).
  // The sum rides along the test: a refit then reads its inliers once, not twice.
  inliers.resize(indices.size());
  std::size_t count = 0;
  double sum_x = 0.0, sum_y = 0.0, sum_z = 0.0;
  for (const auto i : indices) {
    const Eigen::Vector3f p = cloud[i].getVector3fMap();
    const bool inlier = std::abs(plane.signedDistance(p)) <= tolerance;
    inliers[count] = i;
    count += inlier ? 1 : 0;
    sum_x += inlier ? static_cast<double>(p.x()) : 0.0;
    sum_y += inlier ? static_cast<double>(p.y()) : 0.0;
    sum_z += inlier ? static_cast<double>(p.z()) : 0.0;
  }
  inliers.resize(count);
  if (sum) *sum = Eigen::Vector3d(sum_x, sum_y, sum_z);
}

}  // namespace pcl_greenseg
