#include "pcl_greenseg/io/ros_messages.h"

#include "byte_cursor.h"

namespace pcl_greenseg {

namespace {

using detail::ByteCursor;

/// Reads the fields of one message in order; the first field that does not fit records
/// which one it was, and every later read is a no-op, so a parser is a plain list of reads.
class MessageReader {
 public:
  MessageReader(const char* type, const std::uint8_t* data, std::size_t size)
      : type_(type), cursor_(data, size) {}

  void u8(std::uint8_t& out, const char* field) { check(cursor_.readU8(out), field); }
  void u32(std::uint32_t& out, const char* field) { check(cursor_.readU32(out), field); }
  void f32(float& out, const char* field) { check(cursor_.readF32(out), field); }
  void boolean(bool& out, const char* field) {
    std::uint8_t value = 0;
    u8(value, field);
    out = value != 0;
  }
  void time(RosTime& out, const char* field) {
    u32(out.sec, field);
    u32(out.nsec, field);
  }
  void string(std::string& out, const char* field) {
    std::uint32_t length = 0;
    u32(length, field);
    if (ok()) check(cursor_.readBytes(length, out), field, length);
  }
  template <std::size_t N>
  void f64Array(std::array<double, N>& out, const char* field) {
    for (double& value : out) check(ok() && cursor_.readF64(value), field);
  }
  void f64Vector(std::vector<double>& out, const char* field) {
    std::uint32_t count = 0;
    u32(count, field);
    // Checked before the allocation: the count is a file's word, the bytes are what it has.
    if (!ok() || !check(cursor_.remaining() / 8 >= count, field, std::uint64_t{count} * 8)) return;
    out.resize(count);
    for (double& value : out) cursor_.readF64(value);
  }
  void bytes(std::vector<std::uint8_t>& out, const char* field) {
    std::uint32_t length = 0;
    u32(length, field);
    if (!ok() || !check(cursor_.remaining() >= length, field, length)) return;
    out.assign(cursor_.current(), cursor_.current() + length);
    cursor_.skip(length);
  }
  void header(RosHeader& out) {
    u32(out.seq, "header.seq");
    time(out.stamp, "header.stamp");
    string(out.frame_id, "header.frame_id");
  }

  bool ok() const { return error_.empty(); }

  /// True when every field fitted and no byte is left over.
  bool finish(std::string& error) {
    if (ok() && cursor_.remaining() != 0)
      error_ = std::string(type_) + ": " + std::to_string(cursor_.remaining()) +
               " bytes left after the last field";
    error = error_;
    return ok();
  }

 private:
  bool check(bool fits, const char* field, std::uint64_t claimed = 0) {
    if (fits || !ok()) return fits && ok();
    error_ = std::string(type_) + ": field " + field;
    error_ += claimed ? " claims " + std::to_string(claimed) + " bytes, " +
                            std::to_string(cursor_.remaining()) + " left"
                      : " runs past the end of the message";
    return false;
  }

  const char* type_;
  ByteCursor cursor_;
  std::string error_;
};

}  // namespace

bool parseImage(const std::uint8_t* data, std::size_t size, RosImage& out, std::string& error) {
  MessageReader reader("sensor_msgs/Image", data, size);
  reader.header(out.header);
  reader.u32(out.height, "height");
  reader.u32(out.width, "width");
  reader.string(out.encoding, "encoding");
  reader.u8(out.is_bigendian, "is_bigendian");
  reader.u32(out.step, "step");
  reader.bytes(out.data, "data");
  return reader.finish(error);
}

bool parseCameraInfo(const std::uint8_t* data, std::size_t size, RosCameraInfo& out,
                     std::string& error) {
  MessageReader reader("sensor_msgs/CameraInfo", data, size);
  reader.header(out.header);
  reader.u32(out.height, "height");
  reader.u32(out.width, "width");
  reader.string(out.distortion_model, "distortion_model");
  reader.f64Vector(out.D, "D");
  reader.f64Array(out.K, "K");
  reader.f64Array(out.R, "R");
  reader.f64Array(out.P, "P");
  reader.u32(out.binning_x, "binning_x");
  reader.u32(out.binning_y, "binning_y");
  reader.u32(out.roi.x_offset, "roi.x_offset");
  reader.u32(out.roi.y_offset, "roi.y_offset");
  reader.u32(out.roi.height, "roi.height");
  reader.u32(out.roi.width, "roi.width");
  reader.boolean(out.roi.do_rectify, "roi.do_rectify");
  return reader.finish(error);
}

bool parseFloat32(const std::uint8_t* data, std::size_t size, float& out, std::string& error) {
  MessageReader reader("std_msgs/Float32", data, size);
  reader.f32(out, "data");
  return reader.finish(error);
}

bool parseString(const std::uint8_t* data, std::size_t size, std::string& out, std::string& error) {
  MessageReader reader("std_msgs/String", data, size);
  reader.string(out, "data");
  return reader.finish(error);
}

}  // namespace pcl_greenseg
