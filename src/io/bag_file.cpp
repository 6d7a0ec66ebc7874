#include "bag_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

#include "byte_cursor.h"

namespace pcl_greenseg {
namespace detail {

namespace {

std::string at(std::uint64_t offset) { return " at offset " + std::to_string(offset); }

/// The layout shared by records on disk and in chunks: header_len, header, data_len, data.
/// `read` copies `count` bytes at an offset into a buffer and fails past the end.
template <typename ReadFn>
bool parseRecordWith(std::uint64_t size, std::uint64_t offset, ReadFn read, BagRecord& record,
                     std::vector<std::uint8_t>& buffer, std::string& error) {
  record = BagRecord{};
  record.offset = offset;
  std::uint32_t header_size = 0;
  if (offset > size || size - offset < 4 || !read(offset, 4, buffer)) {
    error = "truncated record" + at(offset);
    return false;
  }
  ByteCursor(buffer.data(), 4).readU32(header_size);
  const std::uint64_t header_offset = offset + 4;
  if (size - header_offset < std::uint64_t{header_size} + 4) {
    error = "truncated record" + at(offset) + " (header of " + std::to_string(header_size) +
            " bytes, " + std::to_string(size - header_offset) + " left)";
    return false;
  }
  if (!read(header_offset, header_size, buffer)) {
    error = "truncated record" + at(offset);
    return false;
  }
  std::string why;
  if (!record.header.parse(buffer.data(), header_size, why) ||
      !record.header.getU8("op", record.op, why)) {
    error = "corrupt record header" + at(offset) + ": " + why;
    return false;
  }
  const std::uint64_t size_offset = header_offset + header_size;
  if (!read(size_offset, 4, buffer)) {
    error = "truncated record" + at(offset);
    return false;
  }
  ByteCursor(buffer.data(), 4).readU32(record.data_size);
  record.data_offset = size_offset + 4;
  if (size - record.data_offset < record.data_size) {
    error = "truncated record" + at(offset) + " (data of " + std::to_string(record.data_size) +
            " bytes, " + std::to_string(size - record.data_offset) + " left)";
    return false;
  }
  return true;
}

}  // namespace

bool parseRecord(const std::uint8_t* data, std::size_t size, std::size_t offset, BagRecord& record,
                 std::string& error) {
  auto read = [&](std::uint64_t at_offset, std::size_t count, std::vector<std::uint8_t>& out) {
    if (at_offset > size || size - at_offset < count) return false;
    out.assign(data + at_offset, data + at_offset + count);
    return true;
  };
  std::vector<std::uint8_t> buffer;
  return parseRecordWith(size, offset, read, record, buffer, error);
}

bool BagFile::open(const std::string& path, std::string& error) {
  path_ = path.empty() ? std::string("(empty file name)") : path;
  struct stat info {};
  if (path.empty() || ::stat(path.c_str(), &info) != 0) {
    error = fail(std::string("cannot open: ") + std::strerror(errno));
    return false;
  }
  if (!S_ISREG(info.st_mode)) {
    error = fail("not a regular file");
    return false;
  }
  stream_.close();
  stream_.clear();
  stream_.open(path, std::ios::binary);
  if (!stream_) {
    error = fail(std::string("cannot open: ") + std::strerror(errno));
    return false;
  }
  size_ = static_cast<std::uint64_t>(info.st_size);
  return true;
}

bool BagFile::read(std::uint64_t offset, std::size_t count, std::vector<std::uint8_t>& out,
                   std::string& error) {
  if (offset > size_ || size_ - offset < count) {
    error = fail("truncated record" + at(offset));
    return false;
  }
  out.resize(count);
  stream_.clear();
  stream_.seekg(static_cast<std::streamoff>(offset));
  if (count > 0) stream_.read(reinterpret_cast<char*>(out.data()), std::streamsize(count));
  if (!stream_) {
    error = fail("read error" + at(offset));
    return false;
  }
  return true;
}

bool BagFile::readRecord(std::uint64_t offset, BagRecord& record, std::string& error) {
  std::string read_error;
  auto read = [&](std::uint64_t at_offset, std::size_t count, std::vector<std::uint8_t>& out) {
    return this->read(at_offset, count, out, read_error);
  };
  if (parseRecordWith(size_, offset, read, record, scratch_, error)) return true;
  // An I/O error explains itself better than the "truncated" it causes.
  error = read_error.find("read error") != std::string::npos ? read_error : fail(error);
  return false;
}

bool BagFile::readData(const BagRecord& record, std::vector<std::uint8_t>& out,
                       std::string& error) {
  return read(record.data_offset, record.data_size, out, error);
}

}  // namespace detail
}  // namespace pcl_greenseg
