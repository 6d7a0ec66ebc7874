#include "pcl_greenseg/sim/trajectory.h"

#include <cmath>

#include "pcl_greenseg/sim/greenhouse_layout.h"
#include "pcl_greenseg/sim/random.h"

namespace pcl_greenseg::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
}  // namespace

std::optional<Trajectory::Kind> Trajectory::kindFromString(const std::string& text) {
  if (text == "corridor") return Kind::kCorridor;
  if (text == "rows") return Kind::kRows;
  if (text == "turn") return Kind::kTurn;
  if (text == "change") return Kind::kChange;
  return std::nullopt;
}

std::string Trajectory::toString(Kind kind) {
  switch (kind) {
    case Kind::kCorridor:
      return "corridor";
    case Kind::kRows:
      return "rows";
    case Kind::kTurn:
      return "turn";
    case Kind::kChange:
      return "change";
  }
  return "";
}

void Trajectory::add(double duration, double speed, double yaw_rate) {
  segments_.push_back({duration, speed, yaw_rate, cursor_});
  cursor_.x() += speed * duration * std::cos(cursor_.z());
  cursor_.y() += speed * duration * std::sin(cursor_.z());
  cursor_.z() += yaw_rate * duration;
}

Trajectory::Trajectory(const SceneDescription& scene, const Terrain& terrain, Kind kind,
                       std::uint64_t seed)
    : terrain_(terrain) {
  const GreenhouseLayout layout(scene);
  const double v_row = scene.row_speed, v_corridor = scene.corridor_speed;
  const double w = scene.turn_rate * kDeg;
  const double open = 1e9;
  switch (kind) {
    case Kind::kCorridor:
      cursor_ = Eigen::Vector3d(-2.0, 0.0, 0.0);
      add(open, v_corridor, 0.0);
      break;
    case Kind::kRows:
      cursor_ = Eigen::Vector3d(layout.aisleX(0), -layout.corridorEdge(), -0.5 * kPi);
      add(open, v_row, 0.0);
      break;
    case Kind::kTurn:
      cursor_ = Eigen::Vector3d(layout.aisleX(0), layout.rowEnd(true) - 4.0, 0.5 * kPi);
      add(2.0 / v_row, v_row, 0.0);
      add(kPi / w, 0.0, w);
      add(open, v_row, 0.0);
      break;
    case Kind::kChange: {
      const double y0 = layout.rowStart() + 3.0;
      cursor_ = Eigen::Vector3d(layout.aisleX(0), y0, -0.5 * kPi);
      add(y0 / v_row, v_row, 0.0);
      add(0.5 * kPi / w, 0.0, w);
      add(layout.pitch() / v_corridor, v_corridor, 0.0);
      add(0.5 * kPi / w, 0.0, w);
      add(open, v_row, 0.0);
      break;
    }
  }
  Random rng = Random::stream(seed, 3, 0);
  for (auto* waves : {&roll_, &pitch_}) {
    const double peak = (waves == &roll_ ? scene.roll_amplitude : scene.pitch_amplitude) * kDeg;
    for (int k = 0; k < 3; ++k)
      waves->push_back({peak / 3.0, rng.uniform(0.3, 2.0), rng.uniform(0.0, 2.0 * kPi)});
  }
}

Eigen::Vector3d Trajectory::planar(double t) const {
  double start = 0.0;
  for (std::size_t k = 0; k < segments_.size(); ++k) {
    const Segment& s = segments_[k];
    if (k + 1 < segments_.size() && t > start + s.duration) {
      start += s.duration;
      continue;
    }
    const double dt = t - start;
    return Eigen::Vector3d(s.start.x() + s.speed * dt * std::cos(s.start.z()),
                           s.start.y() + s.speed * dt * std::sin(s.start.z()),
                           s.start.z() + s.yaw_rate * dt);
  }
  return cursor_;
}

Eigen::Isometry3d Trajectory::basePose(double t) const {
  const Eigen::Vector3d p = planar(t);
  auto sum = [t](const std::vector<Wave>& waves) {
    double a = 0.0;
    for (const Wave& w : waves) a += w.amplitude * std::sin(2.0 * kPi * w.frequency * t + w.phase);
    return a;
  };
  // Standing on the base plane: its normal is the body's z before the wheel-level tilt.
  const Eigen::Quaterniond level =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), terrain_.baseNormal());
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (level * Eigen::AngleAxisd(p.z(), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(sum(pitch_), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(sum(roll_), Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = Eigen::Vector3d(p.x(), p.y(), terrain_.baseHeight(p.x(), p.y()));
  return pose;
}

}  // namespace pcl_greenseg::sim
