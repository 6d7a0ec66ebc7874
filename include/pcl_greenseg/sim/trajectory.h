#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pcl_greenseg/sim/scene_description.h"
#include "pcl_greenseg/sim/terrain.h"

namespace pcl_greenseg::sim {

/// The robot paths of the paper's Sec. 5.1, as straight runs and rotations in place
/// (a differential-drive robot turns on the spot), sampled at 10 Hz by the simulation:
/// - corridor: along the corridor centre line, eastwards (+x) from x = -2 m at corridor_speed;
/// - rows: into south aisle 0 (-y) from the corridor edge at row_speed;
/// - turn: in north aisle 0, 4 m before its end: 2 m forward, a 180-degree rotation in place
///   at turn_rate, then back along the aisle;
/// - change: out of north aisle 0 (-y, from 3 m into it) to the corridor centre, rotation to
///   +x, one row pitch along the corridor at corridor_speed, rotation to +y, into aisle 1.
/// The last segment continues as long as frames are asked for.
/// base_link stands on the base plane (z = slope plane, its z axis along the plane normal)
/// and tilts by wheel-level roll and pitch noise: a sum of three sinusoids per angle
/// (0.3-2 Hz, random phases from the seed) scaled to roll/pitch_amplitude peak.
class Trajectory {
 public:
  enum class Kind { kCorridor, kRows, kTurn, kChange };
  static std::optional<Kind> kindFromString(const std::string& text);
  static std::string toString(Kind kind);

  Trajectory(const SceneDescription& scene, const Terrain& terrain, Kind kind, std::uint64_t seed);

  /// base_link -> world at `t` seconds from the start.
  Eigen::Isometry3d basePose(double t) const;
  /// Planar position and heading (yaw, radians from +x) without the tilt noise.
  Eigen::Vector3d planar(double t) const;

 private:
  struct Segment {
    double duration;        ///< [s]; the last one is open-ended
    double speed;           ///< [m/s] along the heading
    double yaw_rate;        ///< [rad/s]
    Eigen::Vector3d start;  ///< x, y, yaw
  };
  void add(double duration, double speed, double yaw_rate);

  const Terrain& terrain_;
  std::vector<Segment> segments_;
  Eigen::Vector3d cursor_;
  struct Wave {
    double amplitude, frequency, phase;
  };
  std::vector<Wave> roll_, pitch_;
};

}  // namespace pcl_greenseg::sim
