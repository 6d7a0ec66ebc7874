#include "pcl_greenseg/io/pcd_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <locale>
#include <set>
#include <sstream>
#include <system_error>
#include <vector>

#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/io/lzf.h>
#include <pcl/io/pcd_io.h>

#include "pcl_greenseg/io/parameters_io.h"

namespace pcl_greenseg {

namespace {

/// Real headers are a few hundred bytes; a file without DATA this early is not a PCD file,
/// and reading further would let a huge random file cost its whole size.
constexpr std::size_t kMaxHeaderBytes = std::size_t{1} << 20;
constexpr std::uint64_t kMaxTextBytes = std::uint64_t{64} << 20;
/// PCL indexes points with a signed 32-bit index_t.
constexpr std::uint64_t kMaxPoints = std::numeric_limits<std::int32_t>::max();
constexpr std::uint64_t kMaxUint32 = std::numeric_limits<std::uint32_t>::max();
/// binary_compressed data starts with two uint32: compressed and uncompressed size.
constexpr std::uint64_t kCompressedSizesBytes = 8;

enum class DataKind { kAscii, kBinary, kBinaryCompressed };

struct PcdHeader {
  std::vector<std::string> names;
  std::vector<std::uint64_t> sizes;
  std::vector<char> types;
  std::vector<std::uint64_t> counts;
  std::uint64_t width = 0;
  std::uint64_t height = 1;
  std::uint64_t points = 0;
  Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  DataKind kind = DataKind::kAscii;
  std::uint64_t data_offset = 0;

  // Bounded by parseHeader (counts < 2^32, sizes <= 8, fewer than 2^20 fields): no overflow.
  std::uint64_t pointSize() const {
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < sizes.size(); ++i) total += sizes[i] * counts[i];
    return total;
  }
  std::uint64_t valuesPerPoint() const {
    std::uint64_t total = 0;
    for (std::uint64_t count : counts) total += count;
    return total;
  }
};

std::string errnoText(int code) { return std::error_code(code, std::generic_category()).message(); }

bool fail(std::string& error, const std::string& path, const std::string& message) {
  error = (path.empty() ? std::string("(empty file name)") : path) + ": " + message;
  return false;
}

bool statRegularFile(const std::string& path, std::uint64_t& size, std::string& error) {
  struct stat info {};
  if (path.empty()) return fail(error, path, "no file name given");
  if (::stat(path.c_str(), &info) != 0) return fail(error, path, errnoText(errno));
  // PCL's reader hangs on a directory; FIFOs and devices would block or never end.
  if (S_ISDIR(info.st_mode)) return fail(error, path, "is a directory, not a file");
  if (!S_ISREG(info.st_mode)) return fail(error, path, "is not a regular file");
  size = static_cast<std::uint64_t>(info.st_size);
  return true;
}

bool openForReading(const std::string& path, std::ifstream& file, std::string& error) {
  errno = 0;
  file.open(path, std::ios::binary);
  if (file) return true;
  return fail(error, path, "cannot open for reading: " + errnoText(errno != 0 ? errno : EIO));
}

bool readBytes(std::ifstream& file, std::uint64_t offset, std::uint64_t count, char* out) {
  file.clear();
  file.seekg(static_cast<std::streamoff>(offset));
  file.read(out, static_cast<std::streamsize>(count));
  return file.gcount() == static_cast<std::streamsize>(count);
}

bool parseUnsigned(const std::string& token, std::uint64_t max, std::uint64_t& out) {
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size() || value > max) return false;
  out = value;
  return true;
}

std::vector<std::string> splitWords(const std::string& line) {
  std::vector<std::string> words;
  std::istringstream stream(line);
  stream.imbue(std::locale::classic());
  for (std::string word; stream >> word;) words.push_back(word);
  return words;
}

bool isKeywordLike(const std::string& word) {
  if (word.size() > 24) return false;
  for (char c : word)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}

/// Parses the header exactly as far as the DATA line. `complete` says `prefix` is the whole
/// file (so a last line without newline still counts).
bool parseHeader(const std::string& prefix, bool complete, PcdHeader& header,
                 std::string& message) {
  std::set<std::string> seen;
  bool has_fields = false, has_size = false, has_type = false, has_count = false;
  bool has_width = false, has_height = false, has_points = false, has_data = false;
  std::size_t position = 0;
  for (int number = 1; !has_data; ++number) {
    std::size_t end = prefix.find('\n', position);
    if (end == std::string::npos && complete && position < prefix.size()) end = prefix.size();
    if (end == std::string::npos) {
      message = complete ? "no DATA line: the header never ends (not a PCD file?)"
                         : "no DATA line in the first 1 MiB (not a PCD file?)";
      return false;
    }
    const std::vector<std::string> words = splitWords(prefix.substr(position, end - position));
    position = std::min(end + 1, prefix.size());
    if (words.empty() || words.front()[0] == '#') continue;

    const std::string& key = words.front();
    const std::vector<std::string> values(words.begin() + 1, words.end());
    const std::string where = "line " + std::to_string(number) + ": ";
    const std::string bad_value = where + "bad " + key + " value ";
    if (!isKeywordLike(key)) {
      message = where + "not a PCD header line (not a PCD file?)";
      return false;
    }
    if (!seen.insert(key).second) {
      message = where + "second " + key + " line";
      return false;
    }
    if (key == "VERSION") {
      if (values.size() != 1) {
        message = where + "VERSION needs one value";
        return false;
      }
    } else if (key == "FIELDS") {
      if (values.empty()) {
        message = where + "FIELDS lists no field";
        return false;
      }
      for (std::size_t i = 0; i < values.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j) {
          // "_" is PCL's padding field and may repeat.
          if (values[i] == values[j] && values[i] != "_") {
            message = where + "field '" + values[i] + "' appears twice";
            return false;
          }
        }
      }
      header.names = values;
      has_fields = true;
    } else if (key == "SIZE") {
      for (const std::string& value : values) {
        std::uint64_t size = 0;
        if (!parseUnsigned(value, 8, size) || (size != 1 && size != 2 && size != 4 && size != 8)) {
          message = bad_value + "'" + value + "' (must be 1, 2, 4 or 8)";
          return false;
        }
        header.sizes.push_back(size);
      }
      has_size = true;
    } else if (key == "TYPE") {
      for (const std::string& value : values) {
        const char type = static_cast<char>(std::toupper(static_cast<unsigned char>(value[0])));
        if (value.size() != 1 || (type != 'I' && type != 'U' && type != 'F')) {
          message = bad_value + "'" + value + "' (must be I, U or F)";
          return false;
        }
        header.types.push_back(type);
      }
      has_type = true;
    } else if (key == "COUNT") {
      for (const std::string& value : values) {
        std::uint64_t count = 0;
        if (!parseUnsigned(value, kMaxUint32, count) || count == 0) {
          message = bad_value + "'" + value + "' (must be a positive integer)";
          return false;
        }
        header.counts.push_back(count);
      }
      has_count = true;
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      std::uint64_t& target = key == "WIDTH"    ? header.width
                              : key == "HEIGHT" ? header.height
                                                : header.points;
      if (values.size() != 1 || !parseUnsigned(values.front(), kMaxUint32, target)) {
        message = where + key + " needs one integer in [0, 4294967295]";
        return false;
      }
      (key == "WIDTH" ? has_width : key == "HEIGHT" ? has_height : has_points) = true;
    } else if (key == "VIEWPOINT") {
      double v[7];
      bool ok = values.size() == 7;
      for (std::size_t i = 0; ok && i < 7; ++i) ok = parseNumber(values[i], v[i]);
      if (!ok) {
        message = where + "VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz)";
        return false;
      }
      header.origin = Eigen::Vector4f(static_cast<float>(v[0]), static_cast<float>(v[1]),
                                      static_cast<float>(v[2]), 0.0f);
      header.orientation = Eigen::Quaternionf(static_cast<float>(v[3]), static_cast<float>(v[4]),
                                              static_cast<float>(v[5]), static_cast<float>(v[6]));
    } else if (key == "DATA") {
      const std::string kind = values.size() == 1 ? values.front() : std::string();
      if (kind == "ascii") {
        header.kind = DataKind::kAscii;
      } else if (kind == "binary") {
        header.kind = DataKind::kBinary;
      } else if (kind == "binary_compressed") {
        header.kind = DataKind::kBinaryCompressed;
      } else {
        message = where + "DATA must be ascii, binary or binary_compressed";
        return false;
      }
      header.data_offset = position;
      has_data = true;
    } else {
      message = where + "unknown header keyword '" + key + "'";
      return false;
    }
  }

  if (!has_fields || !has_size || !has_type) {
    message = std::string("header lacks ") + (!has_fields ? "FIELDS" : !has_size ? "SIZE" : "TYPE");
    return false;
  }
  if (!has_count) header.counts.assign(header.names.size(), 1);
  const std::size_t n = header.names.size();
  if (header.sizes.size() != n || header.types.size() != n || header.counts.size() != n) {
    message = "FIELDS, SIZE, TYPE and COUNT list " + std::to_string(n) + ", " +
              std::to_string(header.sizes.size()) + ", " + std::to_string(header.types.size()) +
              " and " + std::to_string(header.counts.size()) + " entries";
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (header.types[i] == 'F' && header.sizes[i] != 4 && header.sizes[i] != 8) {
      message = "field '" + header.names[i] + "': TYPE F needs SIZE 4 or 8";
      return false;
    }
  }
  if (header.pointSize() > kMaxUint32) {
    message = "points of " + std::to_string(header.pointSize()) + " bytes are too large";
    return false;
  }
  if (!has_width && !has_points) {
    message = "header has neither WIDTH nor POINTS";
    return false;
  }
  if (!has_width && has_height) {
    message = "header has HEIGHT but no WIDTH";
    return false;
  }
  if (!has_width) header.width = header.points;
  // Both factors are below 2^32: the product fits in 64 bits.
  const std::uint64_t grid = header.width * header.height;
  if (!has_points) header.points = grid;
  if (grid != header.points) {
    message = "WIDTH x HEIGHT = " + std::to_string(header.width) + " x " +
              std::to_string(header.height) + " = " + std::to_string(grid) + " but POINTS is " +
              std::to_string(header.points);
    return false;
  }
  if (header.points > kMaxPoints) {
    message = "header claims " + std::to_string(header.points) + " points, more than PCL can index";
    return false;
  }
  return true;
}

/// PCL's ASCII reader silently stores zeros for a short or long line and for missing lines;
/// checking the shape here turns those into errors that name the line.
bool checkAsciiLines(std::ifstream& file, const PcdHeader& header, std::string& message) {
  file.clear();
  file.seekg(static_cast<std::streamoff>(header.data_offset));
  const std::uint64_t values = header.valuesPerPoint();
  std::uint64_t points = 0;
  std::string line;
  for (std::uint64_t number = 1; std::getline(file, line); ++number) {
    const std::size_t words = splitWords(line).size();
    if (words == 0) continue;
    if (words != values || ++points > header.points) {
      message =
          "data line " + std::to_string(number) + ": " +
          (words != values
               ? std::to_string(words) + " values, expected " + std::to_string(values)
               : std::string("more points than the header's ") + std::to_string(header.points));
      return false;
    }
  }
  if (points == header.points) return true;
  message = "header claims " + std::to_string(header.points) + " points but the data has " +
            std::to_string(points);
  return false;
}

/// Checks that the data section can hold what the header claims before anyone allocates
/// for it; `data_bytes` is what a binary reader must then read.
bool checkDataSection(std::ifstream& file, std::uint64_t file_size, const PcdHeader& header,
                      std::uint64_t& data_bytes, std::string& message) {
  const std::uint64_t available = file_size - header.data_offset;
  const std::string claims = "header claims " + std::to_string(header.points) + " points";
  const std::string holds = "the file holds " + std::to_string(available) + " bytes of data";
  const std::uint64_t needed = header.points * header.pointSize();  // < 2^31 * 2^32
  data_bytes = 0;
  if (header.points == 0) return true;
  switch (header.kind) {
    case DataKind::kAscii: {
      // Every value takes at least one character and one separator.
      const std::uint64_t values = header.valuesPerPoint();
      if (header.points > (available + 1) / 2 / values) {
        message = claims + " (" + std::to_string(values) + " values each) but " + holds;
        return false;
      }
      return checkAsciiLines(file, header, message);
    }
    case DataKind::kBinary:
      if (needed > available) {
        message = claims + " of " + std::to_string(header.pointSize()) + " bytes (" +
                  std::to_string(needed) + " bytes) but " + holds;
        return false;
      }
      data_bytes = needed;
      return true;
    case DataKind::kBinaryCompressed: {
      std::uint32_t sizes[2] = {0, 0};
      if (available < kCompressedSizesBytes ||
          !readBytes(file, header.data_offset, kCompressedSizesBytes,
                     reinterpret_cast<char*>(sizes))) {
        message = "binary_compressed data lacks its 8-byte size header: " + holds;
        return false;
      }
      if (sizes[0] > available - kCompressedSizesBytes) {
        message = "compressed block claims " + std::to_string(sizes[0]) + " bytes but " + holds;
        return false;
      }
      if (sizes[1] != needed) {
        message = "compressed block unpacks to " + std::to_string(sizes[1]) + " bytes but " +
                  claims + " of " + std::to_string(header.pointSize()) + " bytes need " +
                  std::to_string(needed);
        return false;
      }
      data_bytes = kCompressedSizesBytes + sizes[0];
      return true;
    }
  }
  return false;
}

/// What PCL's own header parser is given: only the validated header, so that nothing after
/// DATA (PCL keeps parsing "header lines" inside the data) can reach it.
std::string canonicalHeader(const PcdHeader& header) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << "VERSION 0.7\nFIELDS";
  for (const std::string& name : header.names) out << ' ' << name;
  out << "\nSIZE";
  for (std::uint64_t size : header.sizes) out << ' ' << size;
  out << "\nTYPE";
  for (char type : header.types) out << ' ' << type;
  out << "\nCOUNT";
  for (std::uint64_t count : header.counts) out << ' ' << count;
  out << "\nWIDTH " << header.width << "\nHEIGHT " << header.height << "\nPOINTS " << header.points
      << "\nDATA "
      << (header.kind == DataKind::kAscii    ? "ascii"
          : header.kind == DataKind::kBinary ? "binary"
                                             : "binary_compressed")
      << '\n';
  return out.str();
}

/// PCL_ERROR/PCL_WARN from the reader and writer would duplicate our one-line errors.
class QuietPcl {
 public:
  QuietPcl() : previous_(pcl::console::getVerbosityLevel()) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  ~QuietPcl() { pcl::console::setVerbosityLevel(previous_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL previous_;
};

bool readWithPcl(std::ifstream& file, const PcdHeader& header, std::uint64_t data_bytes,
                 pcl::PCLPointCloud2& blob, std::string& message) {
  QuietPcl quiet;
  pcl::PCDReader reader;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_index = 0;
  std::istringstream header_stream(canonicalHeader(header));
  if (reader.readHeader(header_stream, blob, origin, orientation, version, data_type, data_index) <
      0) {
    message = "PCL's reader rejected the header";
    return false;
  }
  blob.is_dense = true;
  if (header.points == 0) return true;
  int status = 0;
  if (header.kind == DataKind::kAscii) {
    file.clear();
    file.seekg(static_cast<std::streamoff>(header.data_offset));
    status = reader.readBodyASCII(file, blob, version);
  } else {
    std::vector<unsigned char> data(data_bytes);
    if (!readBytes(file, header.data_offset, data_bytes, reinterpret_cast<char*>(data.data()))) {
      message = "the file shrank while being read";
      return false;
    }
    status = reader.readBodyBinary(data.data(), blob, version,
                                   header.kind == DataKind::kBinaryCompressed, 0);
  }
  if (status < 0) {
    message = header.kind == DataKind::kBinaryCompressed
                  ? "the compressed point data is corrupt"
                  : "PCL's reader could not read the point data";
    return false;
  }
  if (blob.width != header.width || blob.height != header.height ||
      blob.data.size() != header.points * header.pointSize()) {
    message = "PCL's reader returned an inconsistent cloud";
    return false;
  }
  return true;
}

/// A run of bytes of a file being written.
struct Piece {
  const void* data;
  std::size_t size;
};

/// Writes the pieces one after another: a binary PCD's points go to the file from the cloud
/// itself, not through a copy after the header.
bool writeFileAtomic(const std::string& path, std::initializer_list<Piece> pieces,
                     std::string& error) {
  if (path.empty()) return fail(error, path, "no file name given");
  const std::string temp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) return fail(error, path, "cannot create " + temp + ": " + errnoText(errno));
  std::string problem;
  for (const Piece& piece : pieces) {
    const char* bytes = static_cast<const char*>(piece.data);
    for (std::size_t written = 0; written < piece.size && problem.empty();) {
      const ssize_t n = ::write(fd, bytes + written, piece.size - written);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        problem = "cannot write " + temp + ": " + errnoText(n < 0 ? errno : EIO);
        break;
      }
      written += static_cast<std::size_t>(n);
    }
  }
  // Without fsync a crash soon after the rename can leave an empty file under `path`.
  if (problem.empty() && ::fsync(fd) != 0)
    problem = "cannot sync " + temp + ": " + errnoText(errno);
  if (::close(fd) != 0 && problem.empty())
    problem = "cannot close " + temp + ": " + errnoText(errno);
  if (problem.empty() && std::rename(temp.c_str(), path.c_str()) != 0)
    problem = "cannot rename " + temp + " over it: " + errnoText(errno);
  if (problem.empty()) return true;
  ::unlink(temp.c_str());
  return fail(error, path, problem);
}

std::string fieldNames(const pcl::PCLPointCloud2& blob) {
  std::string names;
  for (const pcl::PCLPointField& field : blob.fields)
    names += (names.empty() ? "" : " ") + field.name;
  return names.empty() ? "none" : names;
}

}  // namespace

bool loadPCD(const std::string& path, PCDCloud& cloud, std::string& error) {
  try {
    std::uint64_t size = 0;
    if (!statRegularFile(path, size, error)) return false;
    if (size == 0) return fail(error, path, "the file is empty");
    std::ifstream file;
    if (!openForReading(path, file, error)) return false;

    std::string prefix(static_cast<std::size_t>(std::min<std::uint64_t>(size, kMaxHeaderBytes)),
                       '\0');
    if (!readBytes(file, 0, prefix.size(), prefix.data()))
      return fail(error, path, "cannot read the header");
    PcdHeader header;
    std::string message;
    std::uint64_t data_bytes = 0;
    pcl::PCLPointCloud2 blob;
    if (!parseHeader(prefix, prefix.size() == size, header, message) ||
        !checkDataSection(file, size, header, data_bytes, message) ||
        !readWithPcl(file, header, data_bytes, blob, message))
      return fail(error, path, message);
    cloud.blob = std::move(blob);
    cloud.sensor_origin = header.origin;
    cloud.sensor_orientation = header.orientation;
    return true;
  } catch (const std::exception& e) {
    return fail(error, path, std::string("cannot read: ") + e.what());
  }
}

bool toXYZL(const pcl::PCLPointCloud2& blob, pcl::PointCloud<pcl::PointXYZL>& cloud,
            std::string& error) {
  std::uint32_t offsets[3] = {0, 0, 0};
  const char* const names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const int index = pcl::getFieldIndex(blob, names[i]);
    if (index < 0) {
      error = std::string("the cloud has no field '") + names[i] +
              "' (fields: " + fieldNames(blob) + ")";
      return false;
    }
    const pcl::PCLPointField& field = blob.fields[static_cast<std::size_t>(index)];
    if (field.datatype != pcl::PCLPointField::FLOAT32 || field.count != 1) {
      error = std::string("field '") + names[i] + "' is not a single float32 (datatype " +
              std::to_string(field.datatype) + ", count " + std::to_string(field.count) + ")";
      return false;
    }
    if (std::uint64_t{field.offset} + sizeof(float) > blob.point_step) {
      error = std::string("field '") + names[i] + "' lies outside the " +
              std::to_string(blob.point_step) + "-byte point";
      return false;
    }
    offsets[i] = field.offset;
  }
  const std::uint64_t width = blob.width, height = blob.height;
  if (width * height > 0 &&
      (std::uint64_t{blob.row_step} < width * blob.point_step ||
       (height - 1) * blob.row_step + width * blob.point_step > blob.data.size())) {
    error = "the cloud's " + std::to_string(blob.data.size()) + " data bytes cannot hold " +
            std::to_string(width) + " x " + std::to_string(height) + " points of " +
            std::to_string(blob.point_step) + " bytes (row_step " + std::to_string(blob.row_step) +
            ")";
    return false;
  }

  cloud.header = blob.header;
  cloud.points.resize(static_cast<std::size_t>(width * height));
  cloud.width = blob.width;
  cloud.height = blob.height;
  bool dense = true;
  for (std::uint64_t row = 0; row < height; ++row) {
    for (std::uint64_t column = 0; column < width; ++column) {
      const std::uint8_t* point = blob.data.data() + row * blob.row_step + column * blob.point_step;
      pcl::PointXYZL& out = cloud.points[static_cast<std::size_t>(row * width + column)];
      std::memcpy(&out.x, point + offsets[0], sizeof(float));
      std::memcpy(&out.y, point + offsets[1], sizeof(float));
      std::memcpy(&out.z, point + offsets[2], sizeof(float));
      out.label = 0;
      dense = dense && std::isfinite(out.x) && std::isfinite(out.y) && std::isfinite(out.z);
    }
  }
  cloud.is_dense = dense;
  return true;
}

namespace {

/// `blob` with its fields one after another in each point, in offset order, when it has
/// padding (false: it has none, write it as it is). PCL's writeBinary would write the padding
/// as "_" fields, and a point type need not initialize it (pcl::PointXYZRGB leaves 12 bytes):
/// the file would not be the same bit for bit from run to run.
bool packFields(const pcl::PCLPointCloud2& blob, pcl::PCLPointCloud2& packed) {
  std::vector<pcl::PCLPointField> fields;
  for (const pcl::PCLPointField& field : blob.fields)
    if (field.name != "_") fields.push_back(field);
  std::sort(fields.begin(), fields.end(),
            [](const auto& a, const auto& b) { return a.offset < b.offset; });
  // Runs of fields that lie next to each other are copied whole: x y z, then the rest.
  struct Run {
    std::uint32_t from, size;
  };
  std::vector<Run> runs;
  std::uint32_t step = 0;
  for (pcl::PCLPointField& field : fields) {
    const auto size = field.count * static_cast<std::uint32_t>(pcl::getFieldSize(field.datatype));
    if (!runs.empty() && runs.back().from + runs.back().size == field.offset)
      runs.back().size += size;
    else
      runs.push_back({field.offset, size});
    field.offset = step;
    step += size;
  }
  if (runs.size() == 1 && runs[0].from == 0 && step == blob.point_step) return false;
  packed.header = blob.header;
  packed.width = blob.width;
  packed.height = blob.height;
  packed.fields = fields;
  packed.is_bigendian = blob.is_bigendian;
  packed.point_step = step;
  packed.row_step = step * blob.width;
  packed.is_dense = blob.is_dense;
  const std::size_t points = std::size_t{blob.width} * blob.height;
  packed.data.resize(points * step);
  std::uint8_t* to = packed.data.data();
  for (std::size_t i = 0; i < points; ++i) {
    const std::uint8_t* point = blob.data.data() + i * blob.point_step;
    for (const Run& run : runs) {
      std::memcpy(to, point + run.from, run.size);
      to += run.size;
    }
  }
  return true;
}

/// The file PCDWriter::writeBinaryCompressed writes, byte for byte, built in memory: PCL's
/// stream version hands its body to the stream one character at a time (ostream_iterator),
/// a third of a single-file pcl_greenseg run. Body: the fields one after another (all the
/// points' x, then all y, ...; "_" padding left out), LZF-compressed, after the compressed
/// and the raw size as 32-bit words. False when PCL's writer would fail too.
bool encodeBinaryCompressed(const pcl::PCLPointCloud2& blob, const Eigen::Vector4f& origin,
                            const Eigen::Quaternionf& orientation, std::string& out) {
  std::vector<const pcl::PCLPointField*> fields;
  std::vector<std::size_t> sizes;
  std::size_t point_bytes = 0;
  for (const pcl::PCLPointField& field : blob.fields) {
    if (field.name == "_") continue;
    fields.push_back(&field);
    sizes.push_back(std::size_t{field.count} * pcl::getFieldSize(field.datatype));
    point_bytes += sizes.back();
  }
  const std::size_t points = std::size_t{blob.width} * blob.height;
  const std::size_t raw = point_bytes * points;
  if (raw == 0 || raw * 3 / 2 > std::numeric_limits<std::uint32_t>::max()) return false;
  std::vector<char> by_field(raw);
  std::size_t start = 0;
  for (std::size_t f = 0; f < fields.size(); ++f) {
    char* to = by_field.data() + start;
    const std::uint8_t* from = blob.data.data() + fields[f]->offset;
    for (std::size_t i = 0; i < points; ++i, to += sizes[f], from += blob.point_step)
      std::memcpy(to, from, sizes[f]);
    start += sizes[f] * points;
  }
  pcl::PCDWriter writer;
  out = writer.generateHeaderBinaryCompressed(blob, origin, orientation);
  out += "DATA binary_compressed\n";
  const std::size_t head = out.size();
  const auto capacity = static_cast<unsigned int>(raw * 3 / 2);
  out.resize(head + 8 + capacity);
  const unsigned int compressed =
      pcl::lzfCompress(by_field.data(), static_cast<unsigned int>(raw), &out[head + 8], capacity);
  if (compressed == 0) return false;
  const auto raw_size = static_cast<std::uint32_t>(raw);
  std::memcpy(&out[head], &compressed, 4);
  std::memcpy(&out[head + 4], &raw_size, 4);
  out.resize(head + 8 + compressed);
  return true;
}

}  // namespace

const char* encodingName(PCDEncoding encoding) {
  return encoding == PCDEncoding::kBinary ? "binary" : "binary_compressed";
}

bool parseEncoding(const std::string& name, PCDEncoding& encoding) {
  for (const PCDEncoding candidate : {PCDEncoding::kBinaryCompressed, PCDEncoding::kBinary}) {
    if (name != encodingName(candidate)) continue;
    encoding = candidate;
    return true;
  }
  return false;
}

bool savePCDAtomic(const std::string& path, const pcl::PCLPointCloud2& blob,
                   const Eigen::Vector4f& sensor_origin,
                   const Eigen::Quaternionf& sensor_orientation, std::string& error,
                   PCDEncoding encoding) {
  try {
    // PCL's writer trusts the layout and would read past the data on an inconsistent cloud.
    if (blob.fields.empty()) return fail(error, path, "cannot write a cloud without fields");
    for (const pcl::PCLPointField& field : blob.fields) {
      const int size = pcl::getFieldSize(field.datatype);
      if (size == 0 || std::uint64_t{field.offset} +
                               std::uint64_t{field.count} * static_cast<std::uint64_t>(size) >
                           blob.point_step)
        return fail(error, path,
                    "field '" + field.name + "' has no valid type or lies outside " + "the " +
                        std::to_string(blob.point_step) + "-byte point");
    }
    const std::uint64_t points = std::uint64_t{blob.width} * blob.height;
    if (blob.data.size() != points * blob.point_step)
      return fail(error, path,
                  "the cloud's " + std::to_string(blob.data.size()) + " data bytes do not match " +
                      std::to_string(blob.width) + " x " + std::to_string(blob.height) +
                      " points of " + std::to_string(blob.point_step) + " bytes");

    QuietPcl quiet;
    // PCL refuses to compress nothing; an empty binary body is still a valid PCD file.
    if (encoding == PCDEncoding::kBinary || points == 0) {
      pcl::PCLPointCloud2 packed;
      const pcl::PCLPointCloud2& body = packFields(blob, packed) ? packed : blob;
      const std::string header =
          pcl::PCDWriter().generateHeaderBinary(body, sensor_origin, sensor_orientation) +
          "DATA binary\n";
      return writeFileAtomic(
          path, {Piece{header.data(), header.size()}, Piece{body.data.data(), body.data.size()}},
          error);
    }
    std::string bytes;
    if (!encodeBinaryCompressed(blob, sensor_origin, sensor_orientation, bytes))
      return fail(error, path, "PCL could not encode the cloud");
    return writeFileAtomic(path, {Piece{bytes.data(), bytes.size()}}, error);
  } catch (const std::exception& e) {
    return fail(error, path, std::string("cannot write: ") + e.what());
  }
}

bool writeTextFileAtomic(const std::string& path, const std::string& text, std::string& error) {
  return writeFileAtomic(path, {Piece{text.data(), text.size()}}, error);
}

bool readTextFile(const std::string& path, std::string& text, std::string& error) {
  try {
    std::uint64_t size = 0;
    if (!statRegularFile(path, size, error)) return false;
    if (size > kMaxTextBytes)
      return fail(error, path, std::to_string(size) + " bytes is too large for a text file");
    std::ifstream file;
    if (!openForReading(path, file, error)) return false;
    std::string content(static_cast<std::size_t>(size), '\0');
    if (!readBytes(file, 0, size, content.data()))
      return fail(error, path, "cannot read the whole file");
    text = std::move(content);
    return true;
  } catch (const std::exception& e) {
    return fail(error, path, std::string("cannot read: ") + e.what());
  }
}

}  // namespace pcl_greenseg
