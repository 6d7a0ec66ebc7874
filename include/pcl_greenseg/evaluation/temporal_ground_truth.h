#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <pcl/pcl_base.h>
#include <Eigen/Geometry>

#include "pcl_greenseg/common/labels.h"

namespace pcl_greenseg {

/// What psi_min is a share of (Sec. 4.4.1).
enum class PsiDenominator {
  kWindow,    ///< the frames of the window, W: the paper's "90 % of the total W frames"
  kObserved,  ///< the frames of the window in which the voxel holds a vote
};

/// What the window of a frame near either end of the sequence is.
enum class WindowEdges {
  kShift,  ///< moved inwards to stay W frames long (the whole sequence when it is shorter)
  kClip,   ///< [t - W/2, t + W/2) cut to the sequence: fewer frames near the ends
};

std::optional<PsiDenominator> psiDenominatorFromString(const std::string& name);
std::string toString(PsiDenominator denominator);
std::optional<WindowEdges> windowEdgesFromString(const std::string& name);
std::string toString(WindowEdges edges);

/// Points of one truth frame, as counted by TemporalGroundTruth::compute.
struct TruthCoverage {
  std::size_t labelled = 0;                     ///< indexed finite points with a label other than 0
  std::size_t defined = 0;                      ///< of those, points whose truth is defined (not 0)
  std::array<std::size_t, kNumLabels> truth{};  ///< output points per truth label
  std::size_t window_first = 0, window_last = 0;  ///< the window [first, last) used

  /// defined / labelled; NaN without labelled points.
  double coverage() const;
};

/// The automatic temporal-consistency ground truth of Sec. 4.4.1. Each frame's labelled
/// cloud (in its base_link) is moved into the world with its pose; the world is cut into
/// cubic voxels, and in each frame a voxel votes the majority label of its points there
/// (label 0 points do not vote; ties go to the first of obstacle, above, noise, ground, so
/// a voxel split between ground and anything else never votes ground). A voxel's label is
/// accepted for frame t when the same label got at least ceil(psi_min * n) of the votes of
/// the window of W frames centred on t, n being the window's length (PsiDenominator::kWindow)
/// or the number of window frames in which the voxel voted (kObserved). When psi_min <= 0.5
/// lets two labels pass, the one with more votes wins and a tie is undefined.
///
/// Usage: addFrame() every frame in time order (only its votes are kept: one entry per
/// voxel it touches), then setInputCloud(cloud of frame t) and compute(t, output). Calling
/// compute for t = 0, 1, 2 ... slides one vote map over the sequence: each frame's votes are
/// added and removed once, so the whole sequence costs O(frames x voxels per frame).
template <typename PointT>
class TemporalGroundTruth : public pcl::PCLBase<PointT> {
 public:
  using Ptr = pcl::shared_ptr<TemporalGroundTruth<PointT>>;
  using ConstPtr = pcl::shared_ptr<const TemporalGroundTruth<PointT>>;
  using PointCloud = pcl::PointCloud<PointT>;

  TemporalGroundTruth() = default;

  /// Edge of the world voxels [m], > 0 (default 0.05). Votes are binned when a frame is
  /// added, so changing it discards every frame added so far.
  void setVoxelSize(double voxel_size);
  double getVoxelSize() const { return voxel_size_; }
  /// W >= 1 frames (default 10); the window of t is [t - floor(W/2), t - floor(W/2) + W).
  void setWindow(std::size_t window) { window_ = window; }
  std::size_t getWindow() const { return window_; }
  /// psi_min in (0, 1] (default 0.9).
  void setPsiMin(double psi_min) { psi_min_ = psi_min; }
  double getPsiMin() const { return psi_min_; }
  void setDenominator(PsiDenominator denominator) { denominator_ = denominator; }
  PsiDenominator getDenominator() const { return denominator_; }
  void setWindowEdges(WindowEdges edges) { edges_ = edges; }
  WindowEdges getWindowEdges() const { return edges_; }
  /// Frames of the whole sequence, when known before all are added (a streaming caller);
  /// 0 (the default) means the frames added so far.
  void setSequenceLength(std::size_t frames) { sequence_length_ = frames; }
  /// By default only points labelled in frame t get a truth (the others were not
  /// classified by the method, so there is nothing to score); true gives every finite
  /// point the accepted label of its voxel.
  void setLabelUnlabelledPoints(bool all) { label_unlabelled_ = all; }
  bool getLabelUnlabelledPoints() const { return label_unlabelled_; }

  /// Adds the next frame: `cloud` in base_link, `world_T_base` its pose (p_world =
  /// world_T_base * p). Non-finite points and label 0 do not vote. Returns false (nothing
  /// added) when a label is not a greenseg label (>= kNumLabels), a point lies outside the
  /// +-2^20 voxels a key holds, or the pose is not finite.
  bool addFrame(const PointCloud& cloud, const Eigen::Isometry3d& world_T_base);
  std::size_t getNumberOfFrames() const { return frames_.size(); }
  /// Forgets every frame.
  void clear();

  /// The window [first, last) of frame t in a sequence of `frames` frames.
  std::pair<std::size_t, std::size_t> windowOf(std::size_t t, std::size_t frames) const;

  /// The truth of frame t: the input cloud (frame t's cloud, as added) with label = the
  /// accepted label of its voxel, 0 where none is; size and organization kept, points not
  /// indexed get 0. Returns false (output untouched) when t or the end of its window has
  /// not been added, the input is missing, or a parameter is out of range.
  bool compute(std::size_t t, PointCloud& output);
  /// Counts of the last successful compute().
  const TruthCoverage& getCoverage() const { return coverage_; }

 protected:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;

  /// One frame's votes: the voxels it touches and the label each votes.
  struct FrameVotes {
    Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
    std::vector<std::uint64_t> keys;
    std::vector<std::uint8_t> labels;
  };
  using VoteCounts = std::array<std::uint32_t, kNumLabels>;
  struct KeyHash {
    std::size_t operator()(std::uint64_t key) const;
  };

  /// Packed voxel key of a world point; false outside the representable range.
  bool voxelKey(const Eigen::Vector3d& p_world, std::uint64_t& key) const;
  /// Moves the vote map from the cached window to [first, last).
  void slideTo(std::size_t first, std::size_t last);
  void addVotes(const FrameVotes& frame);
  void removeVotes(const FrameVotes& frame);
  /// The accepted label of a voxel with these votes in a window of `window_frames`.
  std::uint32_t accepted(const VoteCounts& counts, std::size_t window_frames) const;

 private:
  double voxel_size_ = 0.05;
  std::size_t window_ = 10;
  double psi_min_ = 0.9;
  PsiDenominator denominator_ = PsiDenominator::kWindow;
  WindowEdges edges_ = WindowEdges::kShift;
  std::size_t sequence_length_ = 0;
  bool label_unlabelled_ = false;

  std::vector<FrameVotes> frames_;
  std::unordered_map<std::uint64_t, VoteCounts, KeyHash> votes_;  ///< of the cached window
  std::size_t cached_first_ = 0, cached_last_ = 0;
  TruthCoverage coverage_;
};

}  // namespace pcl_greenseg

#include "pcl_greenseg/evaluation/impl/temporal_ground_truth.hpp"
