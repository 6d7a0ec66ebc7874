#include "pcl_greenseg/sim/depth_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pcl_greenseg/sim/d435_model.h"
#include "pcl_greenseg/sim/random.h"

namespace pcl_greenseg::sim {

namespace {

enum Stream : std::uint64_t { kNoiseStream = 1, kPatchStream = 2 };

struct Ellipse {
  double u, v, a, b;
  template <typename F>
  void forEach(int width, int height, F&& f) const {
    const int v0 = std::max(0, static_cast<int>(std::floor(v - b)));
    const int v1 = std::min(height - 1, static_cast<int>(std::ceil(v + b)));
    const int u0 = std::max(0, static_cast<int>(std::floor(u - a)));
    const int u1 = std::min(width - 1, static_cast<int>(std::ceil(u + a)));
    for (int y = v0; y <= v1; ++y)
      for (int x = u0; x <= u1; ++x) {
        const double du = (x - u) / a, dv = (y - v) / b;
        if (du * du + dv * dv <= 1.0) f(static_cast<std::size_t>(y) * width + x);
      }
  }
};

}  // namespace

DepthRenderer::DepthRenderer(const SceneDescription& scene, const CameraIntrinsics& intrinsics)
    : scene_(scene), intrinsics_(intrinsics) {
  rays_.resize(static_cast<std::size_t>(intrinsics.width) * intrinsics.height);
  norms_.resize(rays_.size());
  for (std::uint32_t v = 0; v < intrinsics.height; ++v)
    for (std::uint32_t u = 0; u < intrinsics.width; ++u)
      rays_[static_cast<std::size_t>(v) * intrinsics.width + u] = Eigen::Vector3d(
          (u - intrinsics.cx) / intrinsics.fx, (v - intrinsics.cy) / intrinsics.fy, 1.0);
  for (std::size_t i = 0; i < rays_.size(); ++i) norms_[i] = rays_[i].norm();
}

void DepthRenderer::render(const World& world, const Eigen::Isometry3d& camera_pose,
                           const ArtefactStrength& strength, std::uint64_t seed,
                           std::uint64_t frame, pcl::PointCloud<pcl::PointXYZL>& cloud,
                           FrameStats* stats) const {
  const int width = static_cast<int>(intrinsics_.width),
            height = static_cast<int>(intrinsics_.height);
  const std::size_t n = rays_.size();
  const SceneDescription& s = scene_;
  FrameStats local;
  FrameStats& st = stats ? *stats : local;
  st = FrameStats();
  const Eigen::Matrix3d rotation = camera_pose.linear();
  const Eigen::Vector3d origin = camera_pose.translation();
  const Terrain& terrain = world.terrain();

  // 1. truth
  std::vector<Pixel>& px = pixels_;
  px.assign(n, Pixel());
  auto direction = [&](std::size_t i) -> Eigen::Vector3d {
    return rotation * (rays_[i] / norms_[i]);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double norm = norms_[i];
    const Eigen::Vector3d dir = direction(i);
    const RayHit hit = world.cast(origin, dir, s.max_range * norm);
    if (hit.kind == RayHit::Kind::kNone) continue;
    const double z = hit.t / norm;
    if (z < s.min_range || z > s.max_range) {
      ++st.out_of_range;
      continue;
    }
    Pixel& p = px[i];
    p.z = z;
    p.label = hit.label;
    p.kind = hit.kind;
    if (hit.kind == RayHit::Kind::kTerrain) {
      const Eigen::Vector3d q = origin + hit.t * dir;
      p.dropout =
          static_cast<float>(s.materials[static_cast<int>(terrain.material(q.x(), q.y()))].dropout);
    } else {
      p.dropout =
          static_cast<float>(world.elementModel(world.primitives()[hit.primitive].element).dropout);
    }
  }
  std::vector<Pixel>& truth = truth_;
  truth = px;
  auto lose = [&](Pixel& p) { p = Pixel(); };

  // 2. stereo shadow
  const double fb = intrinsics_.fx * s.baseline;
  if (s.stereo_shadow) {
    for (int v = 0; v < height; ++v) {
      double m = -std::numeric_limits<double>::infinity();  // max_{j>0} d(u+j) - j
      for (int u = width - 1; u >= 0; --u) {
        const std::size_t i = static_cast<std::size_t>(v) * width + u;
        const double d = truth[i].z > 0.0 ? fb / truth[i].z : 0.0;
        if (truth[i].z > 0.0 && m > d + 0.5) {
          lose(px[i]);
          ++st.shadowed;
        }
        m = std::max(m, d) - 1.0;
      }
    }
  }

  Random rng = Random::stream(seed, kNoiseStream, frame);
  // 3. depth edges, 4. dropout, 5. noise
  const double fly = s.artefacts ? s.flying_rate * strength.halo : 0.0;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * width + u;
      Pixel& p = px[i];
      if (p.z <= 0.0) continue;
      const double z = truth[i].z;
      double background = 0.0;  // nearest farther neighbour across an edge
      bool edge = false;
      const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int x = u + du[k], y = v + dv[k];
        if (x < 0 || y < 0 || x >= width || y >= height) continue;
        const double zn = truth[static_cast<std::size_t>(y) * width + x].z;
        if (zn <= 0.0 || std::abs(zn - z) <= s.edge_jump * std::min(z, zn)) continue;
        edge = true;
        if (zn > z && (background == 0.0 || zn < background)) background = zn;
      }
      if (edge && rng.uniform() < s.edge_dropout) {
        lose(p);
        ++st.edge_lost;
        continue;
      }
      if (background > 0.0 && rng.uniform() < fly) {
        p.z = z + rng.uniform(0.2, 0.8) * (background - z);
        p.label = Label::kNoise;
        ++st.flying;
        continue;
      }
      if (p.dropout > 0.0 && rng.uniform() < p.dropout) {
        lose(p);
        ++st.dropout;
        continue;
      }
      if (s.depth_noise) {
        p.z += rng.normal() * D435Model::depthSigma(z, intrinsics_.fx, s.subpixel, s.baseline);
        if (p.z < s.min_range || p.z > s.max_range) {
          lose(p);
          ++st.out_of_range;
        }
      }
    }
  }

  // 6. artefacts
  if (s.artefacts) {
    Random patches = Random::stream(seed, kPatchStream, frame);
    const double scale = width / 848.0;
    const Eigen::Vector3d up = terrain.baseNormal();
    const int ghosts = patches.poisson(s.ghost_patches * strength.cover);
    for (int g = 0; g < ghosts; ++g) {
      const double a = patches.uniform(20.0, 70.0) * scale;
      const Ellipse e{patches.uniform(0.0, width), patches.uniform(0.35 * height, height), a,
                      a * patches.uniform(0.5, 1.0)};
      e.forEach(width, height, [&](std::size_t i) {
        Pixel& p = px[i];
        if (p.z <= 0.0 || truth[i].kind != RayHit::Kind::kTerrain || p.label == Label::kNoise)
          return;
        if (patches.uniform() >= s.ghost_density) return;
        const double norm = norms_[i];
        const Eigen::Vector3d dir = direction(i);
        const double descent = -dir.dot(up);  // metres below the floor per metre of ray
        if (descent < 0.05) return;
        const double t =
            truth[i].z * norm + patches.uniform(s.ghost_depth_min, s.ghost_depth_max) / descent;
        const Eigen::Vector3d q = origin + t * dir;
        if (t / norm > s.max_range || q.z() >= terrain.height(q.x(), q.y()) - 0.01) return;
        p.z = t / norm;
        p.label = Label::kNoise;
        ++st.ghosts;
      });
    }
    const int blind = patches.poisson(s.saturation_patches * strength.cover);
    for (int b = 0; b < blind; ++b) {
      const double a = patches.uniform(15.0, 50.0) * scale;
      const Ellipse e{patches.uniform(0.0, width), patches.uniform(0.0, height), a,
                      a * patches.uniform(0.5, 1.0)};
      e.forEach(width, height, [&](std::size_t i) {
        if (px[i].z > 0.0 && patches.uniform() < 0.9) {
          lose(px[i]);
          ++st.glare_lost;
        }
      });
    }
    // Flare ghosts of a lens line up on the line from the sun's image point through the
    // image centre; the sun itself is above the view of a camera tilted 30 degrees down.
    const Eigen::Vector3d sun = rotation.transpose() * strength.sun;
    const bool sun_ahead = sun.z() > 0.05;
    const double su = intrinsics_.cx + intrinsics_.fx * sun.x() / std::max(sun.z(), 0.05);
    const double sv = intrinsics_.cy + intrinsics_.fy * sun.y() / std::max(sun.z(), 0.05);
    const int flares = patches.poisson(s.flare_patches * strength.flare);
    for (int f = 0; f < flares; ++f) {
      double cu = patches.uniform(0.0, width), cv = patches.uniform(0.0, height);
      if (sun_ahead) {
        const double k = patches.uniform(0.6, 1.6);
        cu = su + k * (intrinsics_.cx - su);
        cv = sv + k * (intrinsics_.cy - sv);
      }
      const double a = patches.uniform(10.0, 45.0) * scale;
      const Ellipse e{cu, cv, a, a * patches.uniform(0.6, 1.0)};
      e.forEach(width, height, [&](std::size_t i) {
        Pixel& p = px[i];
        if (p.z <= 0.0) return;
        const double r = patches.uniform();
        if (r < s.flare_lost) {
          lose(p);
          ++st.glare_lost;
        } else if (r < s.flare_lost + s.flare_corrupt && p.label != Label::kNoise) {
          p.z *= patches.uniform(0.5, 0.85);
          if (p.z < s.min_range) {
            lose(p);
            ++st.glare_lost;
            return;
          }
          p.label = Label::kNoise;
          ++st.corrupted;
        }
      });
    }
  }

  // output
  cloud.width = intrinsics_.width;
  cloud.height = intrinsics_.height;
  cloud.is_dense = false;
  cloud.resize(n);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    pcl::PointXYZL& q = cloud[i];
    if (px[i].z <= 0.0) {
      q.x = q.y = q.z = nan;
      q.label = 0;
    } else {
      q.x = static_cast<float>(rays_[i].x() * px[i].z);
      q.y = static_cast<float>(rays_[i].y() * px[i].z);
      q.z = static_cast<float>(px[i].z);
      q.label = toValue(px[i].label);
    }
    ++st.labels[q.label];
  }
}

}  // namespace pcl_greenseg::sim
