#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pcl_greenseg/io/camera_intrinsics.h"
#include "pcl_greenseg/io/ros_bag_reader.h"
#include "pcl_greenseg/io/ros_time.h"

namespace pcl_greenseg {

/// One image stream of a RealSense recording, as the SDK lays it out in the bag:
/// /device_<d>/sensor_<s>/<type>_<i>/image/data (sensor_msgs/Image), with its intrinsics on
/// .../<type>_<i>/info/camera_info (sensor_msgs/CameraInfo).
struct RealSenseStream {
  std::string name;  ///< "<type>_<i>", e.g. "Depth_0"
  std::string type;  ///< rs2_stream name: "Depth", "Color", "Infrared", ...
  std::uint32_t device = 0, sensor = 0, index = 0;
  std::string image_topic;
  std::uint32_t image_connection = 0;
  bool has_camera_info = false;
  std::uint32_t camera_info_connection = 0;
  std::uint64_t frame_count = 0;  ///< from the bag's index; 0 when it has none
};

/// One depth image of a recording.
struct DepthFrame {
  std::size_t index = 0;  ///< 0, 1, ... in recording order
  RosTime timestamp;      ///< the image's header stamp (the SDK's frame timestamp)
  RosTime bag_time;       ///< when the recorder wrote it (time since the recording started)
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint16_t> depth;  ///< row-major; metres = depth_scale * value, 0 = no data
};

/// A RealSense .bag recording (ROS bag 2.0 as the RealSense SDK and Viewer write it), read
/// without librealsense: its streams, the intrinsics and depth units of a depth stream, and
/// that stream's frames one at a time, so a long recording never sits in memory.
///
/// Every error is one line naming the file (and, for damage, the byte offset). A damaged
/// recording delivers the frames before the damage, then reports it.
class RealSenseBag {
 public:
  /// Opens the bag, lists its streams and selects the first depth stream (see
  /// selectDepthStream). Fails when the bag is unreadable or has no usable depth stream.
  bool open(const std::string& path, std::string& error);

  const std::string& path() const { return reader_.path(); }
  const std::vector<RealSenseStream>& streams() const { return streams_; }
  /// Indices into streams() of the depth streams, in the order of streams().
  std::vector<std::size_t> depthStreams() const;

  /// Makes streams()[stream] the stream that next() reads: reads its camera_info and the
  /// "Depth Units" option of its sensor, and rewinds. Fails on a stream that is not depth,
  /// has no camera_info, or whose messages are not the expected ROS types; the selection
  /// then stays as it was.
  bool selectDepthStream(std::size_t stream, std::string& error);
  /// The selected depth stream; only after a successful open().
  const RealSenseStream& depthStream() const { return streams_[selected_]; }

  /// Intrinsics of the selected depth stream, depth_scale included.
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  /// False when the bag records no "Depth Units" option: depth_scale is then 0.001 m,
  /// the RealSense default, and warnings() says so.
  bool hasDepthUnits() const { return has_depth_units_; }
  /// Things a user should know that are not errors, one line each.
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// Starts the frames of the selected stream again from the first.
  void rewind();
  /// The next depth frame (mono16 / 16UC1, little-endian, of the camera_info's size).
  /// Returns false at the end (`error` empty) or on an error (`error` set).
  bool next(DepthFrame& frame, std::string& error);
  /// rewind(), then `visitor` for each frame until it returns false or the frames end;
  /// false with `error` on an error, after the frames before it.
  bool forEachDepthFrame(const std::function<bool(const DepthFrame&)>& visitor, std::string& error);

  /// The underlying bag, for topics this class does not interpret.
  const RosBagReader& bag() const { return reader_; }

 private:
  void listStreams();
  bool select(std::size_t stream, std::string& error);
  bool checkType(std::uint32_t connection, const char* type, const char* md5,
                 std::string& error) const;
  bool readStreamInfo(const RealSenseStream& stream, std::string& error);

  RosBagReader reader_;
  bool open_ = false;
  std::vector<RealSenseStream> streams_;
  std::size_t selected_ = 0;
  CameraIntrinsics intrinsics_;
  bool has_depth_units_ = false;
  std::vector<std::string> warnings_;
  std::size_t next_index_ = 0;
};

}  // namespace pcl_greenseg
