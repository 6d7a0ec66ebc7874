#pragma once

#include <cstdint>
#include <vector>

#include <pcl/PointIndices.h>
#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/features/organized_projection.h"
#include "pcl_greenseg/filters/raised_rule.h"
#include "pcl_greenseg/segmentation/ground_plane.h"

namespace pcl_greenseg {

/// The halo of Eqs. 13-16 and what the field profile does about it. A table point within r
/// of an object's wall has wall points in its sphere N_i (Eq. 10): its normal tilts and its
/// kappa rises, so it fails rho_min or kappa_max and becomes obstacle, a band about r wide
/// around every object (on the 45 mOSD learn frames all 166k table points labelled obstacle
/// lie within 20 pixels of an object).
///
/// compute(): for each point it is given (the base ground that failed Eq. 14 or 16), the
/// local surface again from the neighbours of its own surface only, the points j of N_i
/// with |delta_j - delta_i| <= halo_tolerance (delta: signed distance to the global plane).
/// The point is rescued when
///   - no point of another surface (|delta_j - delta_i| > halo_tolerance) lies within
///     halo_clearance of p_i along the plane: the foot of a wall has the wall right above it,
///     a table point 2 cm in front of it does not;
///   - its own-surface neighbourhood still holds n_neighbors points;
///   - that neighbourhood passes rho_min and kappa_max.
/// attach(): rescued points join the verified region only by chains of rescued points that
/// start at the region (8-neighbour pixels, or within r_g without a pixel grid; links within
/// r_g and max_step), each point within halo_tolerance of the delta of the region point its
/// chain started from. They never link two components: the floor of an open box, 1 cm above
/// the table, stays apart from the table however close its rescued rim comes.
/// halo_tolerance = 0 turns the stage off (the paper). Normals and kappa are not changed:
/// Eq. 21 still reads the Eq. 15 kappa of a point that stays rejected.
///
/// Neighbours come from the image grid when a projection is set (the sphere's window,
/// sampled with a step that keeps about 17 x 17 pixels; counts are scaled by the step's
/// square), else from a kd-tree over the surface points.
template <typename PointT>
class HaloSurfaceRefinement : public pcl::PCLBase<PointT> {
 public:
  /// Takes halo_tolerance, halo_clearance, r_neighbors, n_neighbors, rho_min, kappa_max,
  /// r_growing, max_step and the raised rule.
  void setParameters(const GreenSegParameters& parameters);
  void setGroundPlane(const GroundPlane& plane) { plane_ = plane; }
  /// The image grid's projection for the window search; nullptr for the kd-tree.
  void setProjection(const OrganizedProjection* projection) { projection_ = projection; }
  /// The points the neighbourhoods are taken from (P_valid).
  void setSurfaceIndices(const pcl::IndicesConstPtr& surface) { surface_ = surface; }

  /// The input indices that pass on their own surface (sorted as given).
  void compute(pcl::Indices& rescued);
  /// Adds to `region` (sorted) the rescued points chained to it; returns how many.
  std::size_t attach(const pcl::Indices& rescued, pcl::PointIndices& region);

 private:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;

  struct Gathered {
    double moments[10] = {0.0};  ///< n, sum d, sum d d^T (xx xy xz yy yz zz), d = p_j - p_i
    double weight = 1.0;         ///< points each sampled pixel stands for
    bool clear = true;           ///< no other surface within halo_clearance
  };
  void add(Gathered& g, const PointT& p, const PointT& q, float delta_p) const;
  void gatherOrganized(pcl::index_t i, Gathered& g) const;
  bool prepare();
  bool linked(pcl::index_t i, pcl::index_t j) const;

  float tolerance_ = 0.0F, clearance_ = 0.01F, r_ = 0.05F, rho_min_ = 0.9F, kappa_max_ = 0.05F;
  float r_g_ = 0.05F, max_step_ = 0.0F;
  RaisedRule raised_;  ///< Eq. 14's addition for what lies on the floor
  int n_min_ = 30;
  GroundPlane plane_;
  const OrganizedProjection* projection_ = nullptr;
  pcl::IndicesConstPtr surface_;
  bool organized_ = false;
  std::vector<std::uint8_t> in_surface_;  ///< organized: per point, 1 = in P_valid
  std::vector<std::uint8_t> state_;       ///< attach: 0 other, 1 rescued, 2 region
  std::vector<pcl::index_t> queue_;
  std::vector<float> origin_;  ///< attach: delta of the region point a chain started from
  pcl::Indices found_;
  std::vector<float> distances_;
  typename pcl::search::KdTree<PointT>::Ptr tree_;
};

}  // namespace pcl_greenseg
