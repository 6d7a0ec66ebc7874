#pragma once

#include <optional>

#include <Eigen/Geometry>

namespace pcl_greenseg::sim {

/// How strongly each artefact appears in a frame, each in [0, 1]; the scene's rates
/// (ghost_patches, saturation_patches, flare_patches, flying_rate) are multiplied by them.
struct ArtefactStrength {
  double cover = 0.0;  ///< multipath ghosts and saturation blind spots from the cover
  double flare = 0.0;  ///< lens flare: patches of lost and corrupted depth
  double halo = 0.0;   ///< back-lit edges: flying pixels
  Eigen::Vector3d sun = Eigen::Vector3d::UnitZ();  ///< unit vector to the sun, world frame
};

/// The four solar scenarios of the paper's Table 1 (Almeria, 21 April 2026) and the mapping
/// from sun geometry to artefact strength. The mapping follows the paper's Sec. 3.3.1:
/// - elevation gamma drives the cover: the higher the sun, the more light the polyethylene
///   reflects and scatters into the scene (specular saturation, multipath), cover = sin(gamma);
/// - low sun strikes the lens at grazing angles (flare, stray light), strongest when the
///   camera faces it: flare = cos(gamma) (0.25 + 0.75 facing);
/// - azimuth alpha decides back-lighting, halos at edges: halo = 0.25 + 0.75 facing,
/// with facing = max(0, cos(heading - sun bearing)) for the camera's horizontal heading.
struct SolarScenario {
  int hour = 12;
  double elevation_deg = 50.0;  ///< gamma
  double azimuth_deg = 150.0;   ///< alpha, clockwise from north

  /// 8, 10, 12 or 14 (Table 1); nothing for other hours.
  static std::optional<SolarScenario> fromHour(int hour);

  /// Unit vector towards the sun in the world frame (x east, y north, z up).
  Eigen::Vector3d sunDirection() const;

  /// Strengths for a camera whose optical axis points along `camera_forward` (world).
  ArtefactStrength strength(const Eigen::Vector3d& camera_forward) const;
};

}  // namespace pcl_greenseg::sim
