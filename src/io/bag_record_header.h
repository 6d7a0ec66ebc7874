#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

#include "pcl_greenseg/io/ros_time.h"

namespace pcl_greenseg {
namespace detail {

/// Record op codes of ROS bag format 2.0.
enum BagOp : std::uint8_t {
  kOpMessageData = 0x02,
  kOpBagHeader = 0x03,
  kOpIndexData = 0x04,
  kOpChunk = 0x05,
  kOpChunkInfo = 0x06,
  kOpConnection = 0x07,
};

/// The `<len>name=value...` fields of a bag record header (and of a connection record's
/// data, which uses the same layout). Values are raw bytes: integers are little-endian.
class BagRecordHeader {
 public:
  /// Parses `size` bytes; false with a one-line `error` (no file name) when a field length
  /// runs past the end, a field has no '=', or a name repeats.
  bool parse(const std::uint8_t* data, std::size_t size, std::string& error);

  bool has(const std::string& name) const { return fields_.count(name) != 0; }

  /// Typed getters: false with `error` naming the field when it is missing or has the wrong
  /// byte count.
  bool getU8(const std::string& name, std::uint8_t& out, std::string& error) const;
  bool getU32(const std::string& name, std::uint32_t& out, std::string& error) const;
  bool getU64(const std::string& name, std::uint64_t& out, std::string& error) const;
  bool getTime(const std::string& name, RosTime& out, std::string& error) const;
  bool getString(const std::string& name, std::string& out, std::string& error) const;
  /// The value, or `fallback` when the field is absent (optional fields such as callerid).
  std::string stringOr(const std::string& name, const std::string& fallback) const;

 private:
  const std::string* find(const std::string& name, std::size_t size, std::string& error) const;

  std::map<std::string, std::string> fields_;
};

}  // namespace detail
}  // namespace pcl_greenseg
