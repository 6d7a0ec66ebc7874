#pragma once

#include <limits>

#include <pcl/search/kdtree.h>
#include <Eigen/Eigenvalues>

#include "pcl_greenseg/features/local_surface_estimation.h"

namespace pcl_greenseg {

template <typename PointT>
LocalSurfaceEstimation<PointT>::LocalSurfaceEstimation() {
  this->feature_name_ = "LocalSurfaceEstimation";
  // The reference path is the kd-tree: pcl::Feature would otherwise pick OrganizedNeighbor
  // for organized clouds. Unsorted results: the covariance does not care about order.
  this->tree_.reset(new pcl::search::KdTree<PointT>(false));
}

template <typename PointT>
bool LocalSurfaceEstimation<PointT>::initCompute() {
  // Replaces pcl::Feature::initCompute, which would index the tree by the *input* indices
  // when surface == input; here the tree must hold P_valid, not only the base ground.
  if (!pcl::PCLBase<PointT>::initCompute()) return false;
  if (!this->surface_) {
    this->fake_surface_ = true;
    this->surface_ = this->input_;
  }
  if (!(this->search_radius_ > 0.0)) {
    PCL_ERROR("[pcl_greenseg::%s] the search radius r must be positive.\n",
              this->getClassName().c_str());
    return false;
  }
  if (!this->tree_) this->tree_.reset(new pcl::search::KdTree<PointT>(false));
  this->search_parameter_ = this->search_radius_;
  if (surface_indices_) {
    this->tree_->setInputCloud(this->surface_, surface_indices_);
  } else {
    auto finite = pcl::make_shared<pcl::Indices>();
    for (std::size_t i = 0; i < this->surface_->size(); ++i)
      if ((*this->surface_)[i].getVector3fMap().allFinite())
        finite->push_back(static_cast<pcl::index_t>(i));
    this->tree_->setInputCloud(this->surface_, finite);
  }
  return true;
}

template <typename PointT>
void LocalSurfaceEstimation<PointT>::computeFeature(PointCloudOut& output) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  neighbour_counts_.assign(this->indices_->size(), 0);
  pcl::Indices neighbours;
  std::vector<float> squared_distances;
  const auto& surface = *this->surface_;
  for (std::size_t k = 0; k < this->indices_->size(); ++k) {
    pcl::Normal& out = output[k];
    out.normal_x = out.normal_y = out.normal_z = out.curvature = kNaN;
    const PointT& query = (*this->input_)[(*this->indices_)[k]];
    if (!query.getVector3fMap().allFinite()) continue;
    // Eq. 10: every valid point within r, the query itself included.
    this->tree_->radiusSearch(query, this->search_radius_, neighbours, squared_distances);
    const auto count = static_cast<int>(neighbours.size());
    neighbour_counts_[k] = count;
    if (count < min_neighbours_ || count < 3) continue;

    // Eq. 11, two passes in double so that far-away points do not lose the covariance.
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto j : neighbours) centroid += surface[j].getVector3fMap().template cast<double>();
    centroid /= static_cast<double>(count);
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (const auto j : neighbours) {
      const Eigen::Vector3d q = surface[j].getVector3fMap().template cast<double>() - centroid;
      covariance.noalias() += q * q.transpose();
    }
    covariance /= static_cast<double>(count);

    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
    if (solver.info() != Eigen::Success) continue;
    const Eigen::Vector3d& lambda = solver.eigenvalues();  // ascending: lambda_min first
    const double trace = lambda.sum();
    if (!(lambda(1) > 1e-12 * std::max(1e-12, lambda(2)) && trace > 0.0)) continue;
    Eigen::Vector3d m = solver.eigenvectors().col(0);  // Eq. 12
    if (m.z() < 0.0) m = -m;
    out.normal_x = static_cast<float>(m.x());
    out.normal_y = static_cast<float>(m.y());
    out.normal_z = static_cast<float>(m.z());
    out.curvature = static_cast<float>(std::max(0.0, lambda(0)) / trace);  // Eq. 15
  }
}

template <typename PointT>
void LocalSurfaceEstimation<PointT>::computeAligned(pcl::PointCloud<pcl::Normal>& normals,
                                                    std::vector<std::uint32_t>* counts) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  pcl::Normal none;
  none.normal_x = none.normal_y = none.normal_z = none.curvature = kNaN;
  const std::size_t n = this->input_ ? this->input_->size() : 0;
  normals.assign(n, none);
  if (this->input_) {
    normals.width = this->input_->width;
    normals.height = this->input_->height;
    normals.header = this->input_->header;
  }
  if (counts) counts->assign(n, 0);
  PointCloudOut local;
  this->compute(local);
  if (local.size() != this->indices_->size()) return;  // compute() failed
  for (std::size_t k = 0; k < local.size(); ++k) {
    const auto i = (*this->indices_)[k];
    normals[i] = local[k];
    if (counts) (*counts)[i] = static_cast<std::uint32_t>(neighbour_counts_[k]);
  }
}

}  // namespace pcl_greenseg
