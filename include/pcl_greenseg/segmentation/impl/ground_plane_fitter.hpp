#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "pcl_greenseg/segmentation/ground_plane_fitter.h"
#include "pcl_greenseg/segmentation/impl/ground_plane.hpp"

namespace pcl_greenseg {

template <typename PointT>
bool GroundPlaneFitter<PointT>::withinIncline(const GroundPlane& plane) const {
  return plane.inclineDegrees() <= parameters_.max_incline;  // Eq. 4 / 6: |theta| <= theta_max
}

template <typename PointT>
bool GroundPlaneFitter<PointT>::fitRansac(const pcl::Indices& sample, GroundPlane& plane) {
  const std::size_t n = sample.size();
  ransac_hypotheses_ = 0;
  if (n < 3) return false;
  // mt19937's output sequence is fixed by the standard (unlike the distributions), so the
  // same seed gives the same planes on every platform.
  std::mt19937 rng(parameters_.ransac_seed);
  const auto h_ground = static_cast<float>(parameters_.max_surface_height);
  // The sample as planar arrays: the inlier count is a branch-free pass the compiler
  // vectorises.
  auto& xs = sample_x_;
  auto& ys = sample_y_;
  auto& zs = sample_z_;
  xs.resize(n), ys.resize(n), zs.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const PointT& q = (*input_)[sample[k]];
    xs[k] = q.x, ys[k] = q.y, zs[k] = q.z;
  }
  std::size_t best_count = 0;
  bool found = false;
  // The adaptive count: after a best share w of inliers, k hypotheses draw at least one
  // sample of three inliers with probability 1 - (1 - w^3)^k, so the search may stop at
  // k = log(1 - p) / log(1 - w^3). w only grows, so k only shrinks; the seeded draws keep
  // the stop, like the winner, the same on every run.
  const double log_miss = parameters_.ransac_confidence < 1.0
                              ? std::log(1.0 - parameters_.ransac_confidence)
                              : -std::numeric_limits<double>::infinity();
  double needed = static_cast<double>(parameters_.ransac_iterations);
  int iteration = 0;
  for (; iteration < parameters_.ransac_iterations && iteration < needed; ++iteration) {
    const std::size_t a = rng() % n, b = rng() % n, c = rng() % n;
    if (a == b || b == c || a == c) continue;
    const Eigen::Vector3f pa = (*input_)[sample[a]].getVector3fMap();
    const Eigen::Vector3f cross = ((*input_)[sample[b]].getVector3fMap() - pa)
                                      .cross((*input_)[sample[c]].getVector3fMap() - pa);
    const float norm = cross.norm();
    if (!(norm > 1e-9F)) continue;
    GroundPlane hypothesis;
    hypothesis.normal = (cross.z() < 0.0F ? -cross : cross) / norm;
    hypothesis.d = -hypothesis.normal.dot(pa);
    if (!withinIncline(hypothesis)) continue;  // the horizontal prior, Eq. 4
    // Only a count above the best replaces it, so a hypothesis may stop as soon as it
    // cannot get there: the same winner as scoring every one to the end.
    const std::size_t count =
        countInliersAbove(xs.data(), ys.data(), zs.data(), n, hypothesis, h_ground, best_count);
    if (count > best_count) {
      best_count = count;
      plane = hypothesis;
      found = true;
      const double w = static_cast<double>(count) / static_cast<double>(n);
      const double all_inliers = w * w * w;
      if (std::isfinite(log_miss) && all_inliers > 0.0)
        needed = all_inliers >= 1.0 ? 0.0 : log_miss / std::log1p(-all_inliers);
    }
  }
  ransac_hypotheses_ = iteration;
  return found;
}

template <typename PointT>
bool GroundPlaneFitter<PointT>::fitGpf(const pcl::Indices& sample, GroundPlane& plane) const {
  if (sample.size() < 3) return false;
  // Lowest-point representative: the mean height of the lowest share of the points.
  std::vector<float> heights;
  heights.reserve(sample.size());
  for (const auto i : sample) heights.push_back((*input_)[i].z);
  const auto lpr_count = std::max<std::size_t>(
      1,
      static_cast<std::size_t>(parameters_.gpf_lpr_fraction * static_cast<double>(heights.size())));
  std::nth_element(heights.begin(), heights.begin() + static_cast<long>(lpr_count - 1),
                   heights.end());
  std::sort(heights.begin(), heights.begin() + static_cast<long>(lpr_count));
  double lpr = 0.0;
  for (std::size_t k = 0; k < lpr_count; ++k) lpr += heights[k];
  lpr /= static_cast<double>(lpr_count);
  const double seed_height = lpr + parameters_.gpf_seed_threshold;
  pcl::Indices seeds;
  for (const auto i : sample)
    if ((*input_)[i].z < seed_height) seeds.push_back(i);
  if (!fitPlaneLeastSquares(*input_, seeds, plane)) return false;
  const auto h_ground = static_cast<float>(parameters_.max_surface_height);
  pcl::Indices inliers;
  for (int iteration = 0; iteration < parameters_.gpf_iterations; ++iteration) {
    Eigen::Vector3d inlier_sum;
    planeInliers(*input_, sample, plane, h_ground, inliers, &inlier_sum);
    if (!fitPlaneLeastSquares(*input_, inliers, plane, &inlier_sum)) return false;
  }
  return true;
}

template <typename PointT>
bool GroundPlaneFitter<PointT>::segment(pcl::PointIndices& inliers,
                                        pcl::ModelCoefficients& coefficients) {
  inliers.indices.clear();
  coefficients.values.clear();
  plane_found_ = false;
  ransac_hypotheses_ = 0;
  if (!this->initCompute()) return false;
  inliers.header = coefficients.header = input_->header;

  // Work vectors are members: a stream of frames reuses their capacity.
  auto& finite = finite_;
  finite.clear();
  for (const auto i : *indices_)
    if ((*input_)[i].getVector3fMap().allFinite()) finite.push_back(i);

  // Fixed-stride subsample for the hypothesis search: deterministic and spread over the image.
  const std::size_t stride = std::max<std::size_t>(
      1, (finite.size() + static_cast<std::size_t>(parameters_.plane_max_samples) - 1) /
             static_cast<std::size_t>(parameters_.plane_max_samples));
  auto& sample = sample_;
  sample.clear();
  for (std::size_t k = 0; k < finite.size(); k += stride) sample.push_back(finite[k]);

  GroundPlane plane;
  const bool hypothesis = parameters_.plane_method == PlaneMethod::kGpf ? fitGpf(sample, plane)
                                                                        : fitRansac(sample, plane);
  if (hypothesis && withinIncline(plane)) {
    // Eq. 7, iterated towards its fixed point: refit on P_ground^(0) until the inlier set
    // stops changing (at most plane_refinement_iterations times). Once converged the plane is
    // exactly the least-squares plane of the final ground set, so anyone can recompute it
    // from the labels (the stage tools do, and warn when it did not converge).
    const auto h_ground = static_cast<float>(parameters_.max_surface_height);
    const pcl::Indices& refit_set = refine_on_sample_ ? sample : finite;
    Eigen::Vector3d inlier_sum;
    auto& previous = previous_;
    // The refits swap the two sets: both get the room of every point, so a stream of
    // frames allocates nothing whichever of them ends up holding the final set.
    inliers.indices.reserve(finite.size());
    previous.reserve(finite.size());
    planeInliers(*input_, refit_set, plane, h_ground, inliers.indices, &inlier_sum);
    bool refined = true;
    for (int iteration = 0; iteration < parameters_.plane_refinement_iterations; ++iteration) {
      refined = fitPlaneLeastSquares(*input_, inliers.indices, plane, &inlier_sum);
      if (!refined) break;
      previous.swap(inliers.indices);
      planeInliers(*input_, refit_set, plane, h_ground, inliers.indices, &inlier_sum);
      if (inliers.indices == previous) break;
    }
    if (refined && refine_on_sample_ && &refit_set != &finite) {  // once on every point
      planeInliers(*input_, finite, plane, h_ground, inliers.indices, &inlier_sum);
      refined = fitPlaneLeastSquares(*input_, inliers.indices, plane, &inlier_sum);
      if (refined) planeInliers(*input_, finite, plane, h_ground, inliers.indices, &inlier_sum);
    }
    plane_found_ = refined && withinIncline(plane) && !inliers.indices.empty();
  }
  if (plane_found_) {
    plane_ = plane;
    coefficients.values.assign({plane.normal.x(), plane.normal.y(), plane.normal.z(), plane.d});
  } else {
    inliers.indices.clear();
  }
  this->deinitCompute();
  return plane_found_;
}

template <typename PointT>
void GroundPlaneFitter<PointT>::applyLabels(PointCloud& cloud) const {
  const auto h_ground = static_cast<float>(parameters_.max_surface_height);
  const auto robot_height = static_cast<float>(parameters_.robot_height);
  const GroundPlane* plane = plane_found_ ? &plane_ : nullptr;
  for (const auto i : *indices_) {
    const Eigen::Vector3f p = cloud[i].getVector3fMap();
    cloud[i].label =
        p.allFinite()
            ? toValue(classifyBase(p, plane, h_ground, robot_height, parameters_.height_reference))
            : toValue(Label::kUnknown);
  }
}

template <typename PointT>
void GroundPlaneFitter<PointT>::label(PointCloud& output) {
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  segment(inliers, coefficients);
  if (!input_) {
    output.clear();
    return;
  }
  output = *input_;
  for (auto& point : output) point.label = toValue(Label::kUnknown);
  if (!indices_) return;
  applyLabels(output);
}

}  // namespace pcl_greenseg
