#pragma once

#include <cstdint>

namespace pcl_greenseg {

/// ROS1 time (ros::Time): seconds and nanoseconds, as bag records and message headers store it.
struct RosTime {
  std::uint32_t sec = 0;
  std::uint32_t nsec = 0;

  std::uint64_t toNanoseconds() const { return std::uint64_t{sec} * 1000000000u + nsec; }
  double toSeconds() const { return sec + nsec * 1e-9; }
};

inline bool operator==(const RosTime& a, const RosTime& b) {
  return a.sec == b.sec && a.nsec == b.nsec;
}
inline bool operator!=(const RosTime& a, const RosTime& b) { return !(a == b); }
inline bool operator<(const RosTime& a, const RosTime& b) {
  return a.toNanoseconds() < b.toNanoseconds();
}

}  // namespace pcl_greenseg
