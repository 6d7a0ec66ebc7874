#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Geometry>

#include "pcl_greenseg/io/camera_intrinsics.h"
#include "pcl_greenseg/sim/scene_description.h"
#include "pcl_greenseg/sim/solar_scenario.h"
#include "pcl_greenseg/sim/world.h"

namespace pcl_greenseg::sim {

/// What happened to the pixels of one frame.
struct FrameStats {
  std::array<std::size_t, 5> labels{};  ///< points per label value 0..4 (0 = invalid)
  std::size_t ghosts = 0, flying = 0, corrupted = 0;
  std::size_t shadowed = 0, edge_lost = 0, dropout = 0, glare_lost = 0, out_of_range = 0;
};

/// Ray-casts one organized depth frame and applies the D435's noise and artefacts, in this
/// order (each step sees the truth of the previous ones):
/// 1. truth: per pixel the nearest hit (World::cast) and its label; no hit or a depth
///    outside [min_range, max_range] -> invalid;
/// 2. stereo shadow (stereo_shadow): the right imager sits at +baseline along optical x, so a
///    background pixel u is hidden from it when some pixel u + j has disparity
///    d(u + j) - j > d(u) + 0.5 (d = f b / z): the invalid band left of foreground edges that
///    a D435 shows. One right-to-left sweep per row;
/// 3. depth edges (a 4-neighbour more than edge_jump * z away): lost with edge_dropout; with
///    artefacts, foreground edge pixels fly with flying_rate * halo: depth interpolated
///    towards the background, w in [0.2, 0.8] -> noise;
/// 4. dark or specular surfaces: lost with the material's or element class's dropout;
/// 5. depth noise (depth_noise): z + N(0, sigma(z)), sigma of D435Model::depthSigma;
///    a noisy point keeps the label of the surface it measures;
/// 6. artefacts (artefacts, scaled by ArtefactStrength):
///    - multipath ghosts: Poisson(ghost_patches * cover) elliptic image patches (lower 65 % of
///      the image, 20-70 px); a floor pixel in a patch becomes, with ghost_density, a point on
///      the same ray ghost_depth_min..max metres *below* the floor (as a second bounce via the
///      cover would place it) -> noise; kept only when it is below the terrain at its own xy;
///    - saturation blind spots: Poisson(saturation_patches * cover) patches, 90 % lost;
///    - lens flare: Poisson(flare_patches * flare) patches along the line from the sun's image
///      point through the principal point (random when the sun is behind the camera);
///      flare_lost of their pixels lost, flare_corrupt read 15-50 % too near -> noise.
/// Invalid pixels are NaN x y z with label 0. Deterministic: every random draw comes from
/// (seed, frame), in raster order. One renderer per thread.
class DepthRenderer {
 public:
  DepthRenderer(const SceneDescription& scene, const CameraIntrinsics& intrinsics);

  /// `camera_pose`: optical frame -> world. The cloud is organized, in the optical frame.
  void render(const World& world, const Eigen::Isometry3d& camera_pose,
              const ArtefactStrength& strength, std::uint64_t seed, std::uint64_t frame,
              pcl::PointCloud<pcl::PointXYZL>& cloud, FrameStats* stats = nullptr) const;

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

 private:
  SceneDescription scene_;
  CameraIntrinsics intrinsics_;
  std::vector<Eigen::Vector3d> rays_;  ///< per pixel (x, y, 1) of the pinhole model
  std::vector<double> norms_;          ///< |ray|: depth z = range / |ray|
  struct Pixel {
    double z = 0.0;  ///< optical depth; 0 = invalid
    float dropout = 0.0F;
    Label label = Label::kUnknown;
    RayHit::Kind kind = RayHit::Kind::kNone;
  };
  /// Work buffers kept between frames (a frame is 400k pixels): render() is not re-entrant.
  mutable std::vector<Pixel> pixels_, truth_;
};

}  // namespace pcl_greenseg::sim
