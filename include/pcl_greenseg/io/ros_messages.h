#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pcl_greenseg/io/ros_time.h"

namespace pcl_greenseg {

/// Deserialization of the few ROS1 message types a RealSense bag needs, from the bytes a
/// RosBagReader delivers. Each parser checks every length field against the bytes left and
/// wants the bytes to hold exactly one message; on failure it returns false with a one-line
/// `error` (no file name: the caller knows where the bytes came from).

/// The md5sum a bag records for each type: a connection whose md5sum differs has another
/// layout, and its messages must not be parsed as this type.
namespace ros_md5 {
constexpr char kImage[] = "060021388200f6f0f447d0fcd9c64743";
constexpr char kCameraInfo[] = "c9a58c1b0b154e0e6da7578cb991d214";
constexpr char kFloat32[] = "73fcbf46b49191e672908e50842a83d4";
constexpr char kString[] = "992ce8a1687cec8c8bd883ec73ca41d1";
}  // namespace ros_md5

/// std_msgs/Header.
struct RosHeader {
  std::uint32_t seq = 0;
  RosTime stamp;
  std::string frame_id;
};

/// sensor_msgs/Image.
struct RosImage {
  RosHeader header;
  std::uint32_t height = 0;
  std::uint32_t width = 0;
  std::string encoding;  ///< e.g. "mono16", "16UC1", "rgb8"
  std::uint8_t is_bigendian = 0;
  std::uint32_t step = 0;  ///< bytes per row
  std::vector<std::uint8_t> data;
};

/// sensor_msgs/RegionOfInterest.
struct RosRegionOfInterest {
  std::uint32_t x_offset = 0, y_offset = 0, height = 0, width = 0;
  bool do_rectify = false;
};

/// sensor_msgs/CameraInfo.
struct RosCameraInfo {
  RosHeader header;
  std::uint32_t height = 0;
  std::uint32_t width = 0;
  std::string distortion_model;  ///< RealSense writes rs2_distortion names: "Brown Conrady", ...
  std::vector<double> D;
  std::array<double, 9> K{};   ///< row-major [fx 0 cx; 0 fy cy; 0 0 1]
  std::array<double, 9> R{};   ///< row-major rectification rotation
  std::array<double, 12> P{};  ///< row-major 3x4 projection
  std::uint32_t binning_x = 0, binning_y = 0;
  RosRegionOfInterest roi;
};

bool parseImage(const std::uint8_t* data, std::size_t size, RosImage& out, std::string& error);
bool parseCameraInfo(const std::uint8_t* data, std::size_t size, RosCameraInfo& out,
                     std::string& error);
/// std_msgs/Float32 (RealSense option values, e.g. "Depth Units").
bool parseFloat32(const std::uint8_t* data, std::size_t size, float& out, std::string& error);
/// std_msgs/String.
bool parseString(const std::uint8_t* data, std::size_t size, std::string& out, std::string& error);

}  // namespace pcl_greenseg
