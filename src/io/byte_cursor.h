#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace pcl_greenseg {
namespace detail {

/// Reads little-endian values from a byte range that it never leaves: every read checks the
/// bytes left first, so a length field from a hostile file can only make a read fail, never
/// overrun or allocate more than the range holds. ROS1 serializes (bags and messages) in
/// little-endian byte order on every platform.
class ByteCursor {
 public:
  ByteCursor(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::size_t offset() const { return offset_; }
  std::size_t remaining() const { return size_ - offset_; }
  const std::uint8_t* current() const { return data_ + offset_; }

  bool skip(std::size_t count) {
    if (count > remaining()) return false;
    offset_ += count;
    return true;
  }

  bool readU8(std::uint8_t& out) { return readLittleEndian(out); }
  bool readU32(std::uint32_t& out) { return readLittleEndian(out); }
  bool readU64(std::uint64_t& out) { return readLittleEndian(out); }

  bool readF32(float& out) {
    std::uint32_t bits = 0;
    if (!readU32(bits)) return false;
    std::memcpy(&out, &bits, sizeof out);
    return true;
  }
  bool readF64(double& out) {
    std::uint64_t bits = 0;
    if (!readU64(bits)) return false;
    std::memcpy(&out, &bits, sizeof out);
    return true;
  }

  /// `count` raw bytes as a string (bag header values, message strings).
  bool readBytes(std::size_t count, std::string& out) {
    if (count > remaining()) return false;
    out.assign(reinterpret_cast<const char*>(current()), count);
    offset_ += count;
    return true;
  }

 private:
  template <typename T>
  bool readLittleEndian(T& out) {
    if (sizeof(T) > remaining()) return false;
    T value = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) value |= T(data_[offset_ + i]) << (8 * i);
    out = value;
    offset_ += sizeof(T);
    return true;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t offset_ = 0;
};

}  // namespace detail
}  // namespace pcl_greenseg
