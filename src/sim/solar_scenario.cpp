#include "pcl_greenseg/sim/solar_scenario.h"

#include <algorithm>
#include <cmath>

namespace pcl_greenseg::sim {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
}

std::optional<SolarScenario> SolarScenario::fromHour(int hour) {
  switch (hour) {  // Table 1
    case 8:
      return SolarScenario{8, 30.0, 98.0};
    case 10:
      return SolarScenario{10, 40.0, 120.0};
    case 12:
      return SolarScenario{12, 50.0, 150.0};
    case 14:
      return SolarScenario{14, 60.0, 195.0};
    default:
      return std::nullopt;
  }
}

Eigen::Vector3d SolarScenario::sunDirection() const {
  const double el = elevation_deg * kDeg, az = azimuth_deg * kDeg;
  return Eigen::Vector3d(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
}

ArtefactStrength SolarScenario::strength(const Eigen::Vector3d& camera_forward) const {
  const Eigen::Vector2d heading = camera_forward.head<2>();
  const Eigen::Vector2d sun = sunDirection().head<2>();
  double facing = 0.0;
  if (heading.norm() > 1e-9 && sun.norm() > 1e-9)
    facing = std::max(0.0, heading.normalized().dot(sun.normalized()));
  const double el = elevation_deg * kDeg;
  ArtefactStrength s;
  s.cover = std::sin(el);
  s.flare = std::cos(el) * (0.25 + 0.75 * facing);
  s.halo = 0.25 + 0.75 * facing;
  s.sun = sunDirection();
  return s;
}

}  // namespace pcl_greenseg::sim
