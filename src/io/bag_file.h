#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "bag_record_header.h"

namespace pcl_greenseg {
namespace detail {

/// Where one record of a bag (or of a decompressed chunk) lies, with its parsed header.
struct BagRecord {
  std::uint64_t offset = 0;  ///< first byte of header_len
  std::uint8_t op = 0;
  BagRecordHeader header;
  std::uint64_t data_offset = 0;
  std::uint32_t data_size = 0;
  std::uint64_t end() const { return data_offset + data_size; }
};

/// Parses the record at `offset` of a byte range already in memory (a decompressed chunk).
/// False with `error` (no file name, offsets within the range) when the record is damaged.
bool parseRecord(const std::uint8_t* data, std::size_t size, std::size_t offset, BagRecord& record,
                 std::string& error);

/// The bag file on disk: reads records at given offsets, never past the file's size.
/// Errors are complete lines "<path>: ... at offset <n>".
class BagFile {
 public:
  bool open(const std::string& path, std::string& error);
  const std::string& path() const { return path_; }
  std::uint64_t size() const { return size_; }

  /// Reads `count` bytes at `offset` into `out`; the range must lie inside the file.
  bool read(std::uint64_t offset, std::size_t count, std::vector<std::uint8_t>& out,
            std::string& error);
  /// Reads and parses the header of the record at `offset`; its data stays on disk.
  bool readRecord(std::uint64_t offset, BagRecord& record, std::string& error);
  /// Reads the data of `record`.
  bool readData(const BagRecord& record, std::vector<std::uint8_t>& out, std::string& error);

  /// "<path>: <message>", the form of every error of the bag readers.
  std::string fail(const std::string& message) const { return path_ + ": " + message; }

 private:
  std::string path_;
  std::ifstream stream_;
  std::uint64_t size_ = 0;
  std::vector<std::uint8_t> scratch_;
};

}  // namespace detail
}  // namespace pcl_greenseg
