#include "pcl_greenseg/io/realsense_bag.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <regex>

#include "pcl_greenseg/io/ros_messages.h"

namespace pcl_greenseg {

namespace {

/// The topics of a stream as the RealSense SDK's ros_writer names them.
const std::regex kImageTopic(
    R"(^/device_(\d+)/sensor_(\d+)/([A-Za-z][A-Za-z ]*)_(\d+)/image/data$)");
const char kCameraInfoSuffix[] = "/info/camera_info";
const char kDepthType[] = "Depth";
const char kDepthUnitsOption[] = "option/Depth Units/value";

/// Stream numbers are small; anything that does not fit a uint32 is not a stream topic.
bool toU32(const std::string& digits, std::uint32_t& out) {
  const auto result = std::from_chars(digits.data(), digits.data() + digits.size(), out);
  return result.ec == std::errc() && result.ptr == digits.data() + digits.size();
}

std::string sensorPrefix(const RealSenseStream& stream) {
  return "/device_" + std::to_string(stream.device) + "/sensor_" + std::to_string(stream.sensor) +
         "/";
}

/// The SDK records the float32 option value; its shortest decimal form is the value the
/// sensor meant (0.001f reads back as 0.001, not 0.0010000000474974513).
double floatAsWritten(float value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text - 1, value);
  *result.ptr = '\0';
  return std::strtod(text, nullptr);
}

/// Maps the camera_info distortion_model (rs2_distortion names, or ROS's plumb_bob, the
/// forward Brown-Conrady model) to DistortionModel.
bool toDistortion(const RosCameraInfo& info, CameraIntrinsics& out, std::string& warning,
                  std::string& error) {
  const std::string& name = info.distortion_model;
  const bool all_zero = std::all_of(info.D.begin(), info.D.end(), [](double d) { return d == 0; });
  if (name == "Brown Conrady" || name == "plumb_bob") {
    out.model = DistortionModel::kBrownConrady;
  } else if (name == "Inverse Brown Conrady") {
    out.model = DistortionModel::kInverseBrownConrady;
  } else if (name == "None" || name == "none" || name.empty() || all_zero) {
    // Without coefficients every model is the pinhole, whatever it is called.
    if (!(name == "None" || name == "none" || name.empty()))
      warning = "distortion model '" + name + "' has all-zero coefficients: read as none";
    out.model = DistortionModel::kNone;
  } else {
    error = "unsupported distortion model '" + name + "' (with non-zero coefficients)";
    return false;
  }
  out.coeffs.fill(0.0);
  for (std::size_t i = 0; i < info.D.size(); ++i) {
    if (i < out.coeffs.size()) {
      out.coeffs[i] = info.D[i];
    } else if (info.D[i] != 0.0) {
      error = "distortion model '" + name + "' has " + std::to_string(info.D.size()) +
              " coefficients, at most 5 (k1 k2 p1 p2 k3) are supported";
      return false;
    }
  }
  return true;
}

}  // namespace

bool RealSenseBag::open(const std::string& path, std::string& error) {
  open_ = false;
  streams_.clear();
  warnings_.clear();
  selected_ = 0;
  if (!reader_.open(path, error)) return false;
  listStreams();
  const std::vector<std::size_t> depth = depthStreams();
  if (depth.empty()) {
    // In a damaged bag without an index the depth topic may just lie past the damage.
    error =
        reader_.damage().empty()
            ? reader_.path() + ": no depth stream (no topic /device_*/sensor_*/Depth_*/image/data)"
            : reader_.damage() + " (no depth stream before it)";
    return false;
  }
  open_ = selectDepthStream(depth.front(), error);
  return open_;
}

void RealSenseBag::listStreams() {
  for (const BagConnection& connection : reader_.connections()) {
    std::smatch match;
    RealSenseStream stream;
    if (!std::regex_match(connection.topic, match, kImageTopic) ||
        !toU32(match[1], stream.device) || !toU32(match[2], stream.sensor) ||
        !toU32(match[4], stream.index))
      continue;
    stream.type = match[3];
    stream.name = stream.type + "_" + match[4].str();
    stream.image_topic = connection.topic;
    stream.image_connection = connection.id;
    stream.frame_count = reader_.messageCount(connection.id);
    const std::string info_topic = sensorPrefix(stream) + stream.name + kCameraInfoSuffix;
    for (const BagConnection& other : reader_.connections()) {
      if (other.topic != info_topic) continue;
      stream.has_camera_info = true;
      stream.camera_info_connection = other.id;
      break;
    }
    streams_.push_back(stream);
  }
}

std::vector<std::size_t> RealSenseBag::depthStreams() const {
  std::vector<std::size_t> depth;
  for (std::size_t i = 0; i < streams_.size(); ++i)
    if (streams_[i].type == kDepthType) depth.push_back(i);
  return depth;
}

bool RealSenseBag::checkType(std::uint32_t connection, const char* type, const char* md5,
                             std::string& error) const {
  const BagConnection* found = reader_.connection(connection);
  if (found->type == type && found->md5sum == md5) return true;
  error = reader_.path() + ": topic " + found->topic + " holds " + found->type + " (md5 " +
          found->md5sum + "), expected " + type + " (md5 " + md5 + ")";
  return false;
}

bool RealSenseBag::selectDepthStream(std::size_t index, std::string& error) {
  const bool selected = select(index, error);
  rewind();  // reading the stream info moved the bag: back to the frames of the selection
  return selected;
}

bool RealSenseBag::select(std::size_t index, std::string& error) {
  if (index >= streams_.size() || streams_[index].type != kDepthType) {
    error = reader_.path() + ": stream " + std::to_string(index) + " is not a depth stream";
    return false;
  }
  const RealSenseStream& stream = streams_[index];
  if (!stream.has_camera_info) {
    const std::string missing = "depth stream " + stream.name + " has no camera_info (topic " +
                                sensorPrefix(stream) + stream.name + kCameraInfoSuffix + ")";
    error = reader_.damage().empty() ? reader_.path() + ": " + missing
                                     : reader_.damage() + " (" + missing + " before it)";
    return false;
  }
  if (!checkType(stream.image_connection, "sensor_msgs/Image", ros_md5::kImage, error) ||
      !checkType(stream.camera_info_connection, "sensor_msgs/CameraInfo", ros_md5::kCameraInfo,
                 error) ||
      !readStreamInfo(stream, error))
    return false;
  selected_ = index;
  return true;
}

bool RealSenseBag::readStreamInfo(const RealSenseStream& stream, std::string& error) {
  const std::string units_topic = sensorPrefix(stream) + kDepthUnitsOption;
  const BagConnection* units = nullptr;
  for (const BagConnection& connection : reader_.connections())
    if (connection.topic == units_topic) units = &connection;
  if (units && !checkType(units->id, "std_msgs/Float32", ros_md5::kFloat32, error)) return false;

  std::vector<std::uint32_t> wanted{stream.camera_info_connection};
  if (units) wanted.push_back(units->id);
  bool have_info = false, have_units = false;
  CameraIntrinsics intrinsics;
  std::string why, warning;
  auto fail = [&](const BagMessage& message, const std::string& what) {
    why = what + " (message in the chunk at offset " + std::to_string(message.chunk_offset) + ")";
    return false;
  };
  // The first message of each is the one in force when recording started.
  auto visit = [&](const BagMessage& message) {
    std::string parse_error;
    if (message.connection == stream.camera_info_connection && !have_info) {
      RosCameraInfo info;
      if (!parseCameraInfo(message.data, message.size, info, parse_error))
        return fail(message, parse_error);
      if (info.width == 0 || info.height == 0 || !(info.K[0] > 0) || !(info.K[4] > 0))
        return fail(message, "uncalibrated camera_info (zero size or focal length)");
      intrinsics.width = info.width;
      intrinsics.height = info.height;
      intrinsics.fx = info.K[0];
      intrinsics.fy = info.K[4];
      intrinsics.cx = info.K[2];
      intrinsics.cy = info.K[5];
      if (!toDistortion(info, intrinsics, warning, parse_error)) return fail(message, parse_error);
      have_info = true;
    } else if (units && message.connection == units->id && !have_units) {
      float value = 0;
      if (!parseFloat32(message.data, message.size, value, parse_error))
        return fail(message, parse_error);
      if (!std::isfinite(value) || !(value > 0))
        return fail(message, "Depth Units " + std::to_string(value) + " is not positive");
      intrinsics.depth_scale = floatAsWritten(value);
      have_units = true;
    }
    return !(have_info && (have_units || !units));
  };
  // Damage after the stream info belongs to the frames: next() reports it there.
  std::string read_error;
  reader_.forEachMessage(visit, read_error, wanted);
  if (!why.empty()) {
    error = reader_.path() + ": depth stream " + stream.name + ": " + why;
    return false;
  }
  if (!have_info) {
    error = read_error.empty() ? reader_.path() + ": depth stream " + stream.name +
                                     ": its camera_info topic holds no message"
                               : read_error;
    return false;
  }
  // Whatever camera_info holds must make usable intrinsics: a size of 16 x 4160749580
  // would otherwise reach the depth decoder and every caller's allocation.
  if (const std::string problem = intrinsics.validate(); !problem.empty()) {
    error = reader_.path() + ": depth stream " + stream.name + ": camera_info: " + problem;
    return false;
  }
  warnings_.clear();
  if (!warning.empty()) warnings_.push_back(warning);
  has_depth_units_ = have_units;
  if (!have_units)
    warnings_.push_back("no Depth Units option (topic " + units_topic +
                        "): depth scale 0.001 m assumed");
  intrinsics_ = intrinsics;
  return true;
}

void RealSenseBag::rewind() {
  if (streams_.empty()) return;
  reader_.rewind({streams_[selected_].image_connection});
  next_index_ = 0;
}

bool RealSenseBag::next(DepthFrame& frame, std::string& error) {
  if (!open_) {
    error = "no RealSense bag is open";
    return false;
  }
  BagMessage message;
  if (!reader_.next(message, error)) return false;
  const std::string where = reader_.path() + ": depth frame " + std::to_string(next_index_) +
                            " (in the chunk at offset " + std::to_string(message.chunk_offset) +
                            "): ";
  RosImage image;
  std::string why;
  if (!parseImage(message.data, message.size, image, why)) {
    error = where + why;
    return false;
  }
  if (image.encoding != "mono16" && image.encoding != "16UC1") {
    error = where + "encoding '" + image.encoding + "', expected mono16 or 16UC1";
    return false;
  }
  if (image.is_bigendian) {
    error = where + "big-endian depth is not supported";
    return false;
  }
  if (image.width != intrinsics_.width || image.height != intrinsics_.height) {
    error = where + std::to_string(image.width) + "x" + std::to_string(image.height) +
            ", its camera_info says " + std::to_string(intrinsics_.width) + "x" +
            std::to_string(intrinsics_.height);
    return false;
  }
  const std::uint64_t row_bytes = std::uint64_t{image.width} * 2;
  if (image.step < row_bytes || std::uint64_t{image.step} * image.height != image.data.size()) {
    error = where + "step " + std::to_string(image.step) + " and " +
            std::to_string(image.data.size()) + " data bytes do not fit " +
            std::to_string(image.width) + "x" + std::to_string(image.height) + " mono16";
    return false;
  }
  frame.index = next_index_++;
  frame.timestamp = image.header.stamp;
  frame.bag_time = message.time;
  frame.width = image.width;
  frame.height = image.height;
  frame.depth.resize(std::size_t{image.width} * image.height);
  for (std::uint32_t v = 0; v < image.height; ++v) {
    const std::uint8_t* row = image.data.data() + std::size_t{v} * image.step;
    std::uint16_t* out = frame.depth.data() + std::size_t{v} * image.width;
    for (std::uint32_t u = 0; u < image.width; ++u)
      out[u] = static_cast<std::uint16_t>(row[2 * u] | (row[2 * u + 1] << 8));
  }
  return true;
}

bool RealSenseBag::forEachDepthFrame(const std::function<bool(const DepthFrame&)>& visitor,
                                     std::string& error) {
  rewind();
  DepthFrame frame;
  while (next(frame, error))
    if (!visitor(frame)) return true;
  return error.empty();
}

}  // namespace pcl_greenseg
