#pragma once

#include <pcl/point_types.h>
#include <Eigen/Core>

#include "pcl_greenseg/filters/raised_rule.h"

namespace pcl_greenseg {

/// The label decision of the verification stage for one point (|N_i| >= n_neighbors,
/// Eqs. 14, 16 and the noise rule of Eq. 21) proven for a neighbourhood N_i that is known only
/// between two point sets, inner ⊆ N_i ⊆ outer.
///
/// The organized path brackets the sphere of Eq. 10 with image tiles: those wholly inside it
/// and those not wholly outside. Scatter matrices only grow with their point set
/// (M_N = M_inner + a positive semi-definite rest), so the eigenvalues of M_inner bound N_i's
/// from below (Weyl), Rayleigh quotients over outer bound them from above, and from those
/// follow bounds on kappa_i = lambda_0 / tr and on the angle of m_i to the plane normal
/// (Davis-Kahan in its 3 x 3 form). When the bounds put the point on one side of every
/// threshold the label is the sphere's without visiting a single point of it.
class NeighbourhoodBracket {
 public:
  /// Moments about the query point p: n, sum d, sum d d^T with d = q - p, in the order
  /// n, x, y, z, xx, xy, xz, yy, yz, zz.
  using Moments = double[10];

  enum class Verdict {
    kUncertain,  ///< a threshold lies inside the bounds: ask the exact sphere
    kCandidate,  ///< rho_i >= rho_min and kappa_i <= kappa_max (Eqs. 14, 16)
    kObstacle,   ///< rejected, kappa_i <= kappa_noise: rejected ground -> obstacle (Eq. 21)
    kNoise,      ///< |N_i| < n_neighbors, or rejected with kappa_i > kappa_noise (Eq. 21)
  };

  struct Thresholds {
    int n_neighbors = 30;
    double rho_min = 0.9;
    double kappa_max = 0.05;
    double kappa_noise = 0.25;
  };

  explicit NeighbourhoodBracket(const Thresholds& thresholds) : thresholds_(thresholds) {}

  /// The verdict for the bracket (inner, outer) about p, the ground-plane normal n. Unless
  /// kUncertain, `out` and `count` are those of `inner` — its normal (z up) and curvature,
  /// its size — and they give the same verdict when filtered like the sphere's would (or a
  /// NaN normal and the size of outer for too few neighbours).
  /// `needed_low`, `needed_high`: the fewest and the most neighbours the points behind the
  /// bracket need (they differ under density_fill); 0 = thresholds.n_neighbors.
  /// `raised`: the raised rule some of those points are filtered by too (null = none): a
  /// candidate it may both pass and reject within the bounds is kUncertain.
  Verdict decide(const Moments& inner, const Moments& outer, const Eigen::Vector3d& n,
                 pcl::Normal& out, int& count, int needed_low = 0, int needed_high = 0,
                 const RaisedRule* raised = nullptr) const;

  /// Relative slack on every threshold: the exact path rounds in float.
  static constexpr double kSlack = 1e-4;

 private:
  Thresholds thresholds_;
};

}  // namespace pcl_greenseg
