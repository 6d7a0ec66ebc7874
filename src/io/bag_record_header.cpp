#include "bag_record_header.h"

#include "byte_cursor.h"

namespace pcl_greenseg {
namespace detail {

namespace {

/// Decodes a little-endian value of exactly `value.size()` bytes.
std::uint64_t littleEndian(const std::string& value) {
  std::uint64_t result = 0;
  for (std::size_t i = 0; i < value.size(); ++i)
    result |= std::uint64_t(static_cast<unsigned char>(value[i])) << (8 * i);
  return result;
}

}  // namespace

bool BagRecordHeader::parse(const std::uint8_t* data, std::size_t size, std::string& error) {
  fields_.clear();
  ByteCursor cursor(data, size);
  while (cursor.remaining() > 0) {
    const std::size_t field_offset = cursor.offset();
    std::uint32_t length = 0;
    std::string field;
    if (!cursor.readU32(length) || !cursor.readBytes(length, field)) {
      error = "header field at byte " + std::to_string(field_offset) + " runs past the header";
      return false;
    }
    const std::size_t equals = field.find('=');
    if (equals == std::string::npos) {
      error = "header field at byte " + std::to_string(field_offset) + " has no '='";
      return false;
    }
    std::string name = field.substr(0, equals);
    if (!fields_.emplace(name, field.substr(equals + 1)).second) {
      error = "header field '" + name + "' appears twice";
      return false;
    }
  }
  return true;
}

const std::string* BagRecordHeader::find(const std::string& name, std::size_t size,
                                         std::string& error) const {
  const auto it = fields_.find(name);
  if (it == fields_.end()) {
    error = "header field '" + name + "' is missing";
    return nullptr;
  }
  if (size != 0 && it->second.size() != size) {
    error = "header field '" + name + "' has " + std::to_string(it->second.size()) +
            " bytes, expected " + std::to_string(size);
    return nullptr;
  }
  return &it->second;
}

bool BagRecordHeader::getU8(const std::string& name, std::uint8_t& out, std::string& error) const {
  const std::string* value = find(name, 1, error);
  if (value) out = static_cast<std::uint8_t>(littleEndian(*value));
  return value != nullptr;
}

bool BagRecordHeader::getU32(const std::string& name, std::uint32_t& out,
                             std::string& error) const {
  const std::string* value = find(name, 4, error);
  if (value) out = static_cast<std::uint32_t>(littleEndian(*value));
  return value != nullptr;
}

bool BagRecordHeader::getU64(const std::string& name, std::uint64_t& out,
                             std::string& error) const {
  const std::string* value = find(name, 8, error);
  if (value) out = littleEndian(*value);
  return value != nullptr;
}

bool BagRecordHeader::getTime(const std::string& name, RosTime& out, std::string& error) const {
  const std::string* value = find(name, 8, error);
  if (!value) return false;
  out.sec = static_cast<std::uint32_t>(littleEndian(value->substr(0, 4)));
  out.nsec = static_cast<std::uint32_t>(littleEndian(value->substr(4, 4)));
  return true;
}

bool BagRecordHeader::getString(const std::string& name, std::string& out,
                                std::string& error) const {
  const std::string* value = find(name, 0, error);
  if (value) out = *value;
  return value != nullptr;
}

std::string BagRecordHeader::stringOr(const std::string& name, const std::string& fallback) const {
  const auto it = fields_.find(name);
  return it == fields_.end() ? fallback : it->second;
}

}  // namespace detail
}  // namespace pcl_greenseg
