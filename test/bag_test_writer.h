#pragma once

// Test-only writer of small ROS bag 2.0 files, so the readers can be tested on bags whose
// every byte is known: compressions the real fixture does not use, missing topics, wrong
// message contents. One chunk holds every message; the index follows it as rosbag writes it.

#include <bzlib.h>
#include <lz4frame.h>
#include <stdlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pcl_greenseg/io/ros_messages.h"
#include "pcl_greenseg/io/ros_time.h"

namespace bag_test {

using Bytes = std::vector<std::uint8_t>;

inline void putU32(Bytes& out, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
}
inline void putU64(Bytes& out, std::uint64_t value) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
}
inline void putBytes(Bytes& out, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  out.insert(out.end(), bytes, bytes + size);
}
inline void putString(Bytes& out, const std::string& text) {
  putU32(out, static_cast<std::uint32_t>(text.size()));
  putBytes(out, text.data(), text.size());
}
inline void putF64(Bytes& out, double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  putU64(out, bits);
}
inline void putTime(Bytes& out, pcl_greenseg::RosTime time) {
  putU32(out, time.sec);
  putU32(out, time.nsec);
}

/// Record header fields, in order: name and raw value.
using Fields = std::vector<std::pair<std::string, Bytes>>;

inline Bytes u8Field(std::uint8_t value) { return Bytes{value}; }
inline Bytes u32Field(std::uint32_t value) {
  Bytes out;
  putU32(out, value);
  return out;
}
inline Bytes u64Field(std::uint64_t value) {
  Bytes out;
  putU64(out, value);
  return out;
}
inline Bytes timeField(pcl_greenseg::RosTime time) {
  Bytes out;
  putTime(out, time);
  return out;
}
inline Bytes textField(const std::string& text) { return Bytes(text.begin(), text.end()); }

inline Bytes encodeFields(const Fields& fields) {
  Bytes out;
  for (const auto& [name, value] : fields) {
    putU32(out, static_cast<std::uint32_t>(name.size() + 1 + value.size()));
    putBytes(out, name.data(), name.size());
    out.push_back('=');
    putBytes(out, value.data(), value.size());
  }
  return out;
}

inline void putRecord(Bytes& out, const Fields& header, const Bytes& data) {
  const Bytes encoded = encodeFields(header);
  putU32(out, static_cast<std::uint32_t>(encoded.size()));
  putBytes(out, encoded.data(), encoded.size());
  putU32(out, static_cast<std::uint32_t>(data.size()));
  putBytes(out, data.data(), data.size());
}

inline Bytes compress(const std::string& compression, const Bytes& data) {
  if (compression == "bz2") {
    unsigned int size = static_cast<unsigned int>(data.size() + data.size() / 100 + 600);
    Bytes out(size);
    if (BZ2_bzBuffToBuffCompress(reinterpret_cast<char*>(out.data()), &size,
                                 const_cast<char*>(reinterpret_cast<const char*>(data.data())),
                                 static_cast<unsigned int>(data.size()), 9, 0, 0) != BZ_OK)
      throw std::runtime_error("BZ2 compression failed");
    out.resize(size);
    return out;
  }
  if (compression == "lz4") {
    Bytes out(LZ4F_compressFrameBound(data.size(), nullptr));
    const std::size_t size =
        LZ4F_compressFrame(out.data(), out.size(), data.data(), data.size(), nullptr);
    if (LZ4F_isError(size)) throw std::runtime_error("LZ4 compression failed");
    out.resize(size);
    return out;
  }
  return data;  // "none", or an unknown name stored as is
}

struct Connection {
  std::uint32_t id = 0;
  std::string topic, type, md5sum, definition;
};

struct Message {
  std::uint32_t connection = 0;
  pcl_greenseg::RosTime time;
  Bytes data;
};

/// Builds a bag 2.0 file: magic, bag header (padded to 4096 bytes as rosbag pads it), one
/// chunk with each connection record before its first message, the chunk's index data, then
/// the index: connection records and one chunk info.
class BagWriter {
 public:
  void addConnection(const Connection& connection) { connections_.push_back(connection); }
  void addMessage(std::uint32_t connection, pcl_greenseg::RosTime time, Bytes data) {
    messages_.push_back({connection, time, std::move(data)});
  }

  Bytes build(const std::string& compression = "none") const {
    Bytes chunk;
    std::map<std::uint32_t, std::vector<std::pair<pcl_greenseg::RosTime, std::uint32_t>>> index;
    std::map<std::uint32_t, bool> written;
    for (const Message& message : messages_) {
      if (!written[message.connection]) {
        putConnection(chunk, find(message.connection));
        written[message.connection] = true;
      }
      index[message.connection].push_back({message.time, static_cast<std::uint32_t>(chunk.size())});
      putRecord(chunk,
                {{"op", u8Field(0x02)},
                 {"conn", u32Field(message.connection)},
                 {"time", timeField(message.time)}},
                message.data);
    }
    Bytes bag;
    const std::string magic = "#ROSBAG V2.0\n";
    putBytes(bag, magic.data(), magic.size());
    const std::size_t header_at = bag.size();
    putBagHeader(bag, 0);
    const std::uint64_t chunk_pos = bag.size();
    putRecord(bag,
              {{"op", u8Field(0x05)},
               {"compression", textField(compression)},
               {"size", u32Field(static_cast<std::uint32_t>(chunk.size()))}},
              compress(compression, chunk));
    for (const auto& [id, entries] : index) {
      Bytes data;
      for (const auto& [time, offset] : entries) {
        putTime(data, time);
        putU32(data, offset);
      }
      putRecord(bag,
                {{"op", u8Field(0x04)},
                 {"ver", u32Field(1)},
                 {"conn", u32Field(id)},
                 {"count", u32Field(static_cast<std::uint32_t>(entries.size()))}},
                data);
    }
    const std::uint64_t index_pos = bag.size();
    for (const Connection& connection : connections_) putConnection(bag, connection);
    Bytes counts;
    for (const auto& [id, entries] : index) {
      putU32(counts, id);
      putU32(counts, static_cast<std::uint32_t>(entries.size()));
    }
    const pcl_greenseg::RosTime start =
        messages_.empty() ? pcl_greenseg::RosTime{} : messages_.front().time;
    const pcl_greenseg::RosTime end = messages_.empty() ? start : messages_.back().time;
    putRecord(bag,
              {{"op", u8Field(0x06)},
               {"ver", u32Field(1)},
               {"chunk_pos", u64Field(chunk_pos)},
               {"start_time", timeField(start)},
               {"end_time", timeField(end)},
               {"count", u32Field(static_cast<std::uint32_t>(index.size()))}},
              counts);
    // Now that the index position is known, rewrite the (fixed-size) bag header.
    Bytes header;
    putBagHeader(header, index_pos);
    std::copy(header.begin(), header.end(), bag.begin() + header_at);
    return bag;
  }

 private:
  const Connection& find(std::uint32_t id) const {
    for (const Connection& connection : connections_)
      if (connection.id == id) return connection;
    throw std::runtime_error("message on an unknown connection");
  }

  void putConnection(Bytes& out, const Connection& connection) const {
    putRecord(out,
              {{"op", u8Field(0x07)},
               {"conn", u32Field(connection.id)},
               {"topic", textField(connection.topic)}},
              encodeFields({{"topic", textField(connection.topic)},
                            {"type", textField(connection.type)},
                            {"md5sum", textField(connection.md5sum)},
                            {"message_definition", textField(connection.definition)}}));
  }

  void putBagHeader(Bytes& out, std::uint64_t index_pos) const {
    const Fields fields = {
        {"op", u8Field(0x03)},
        {"index_pos", u64Field(index_pos)},
        {"conn_count", u32Field(static_cast<std::uint32_t>(connections_.size()))},
        {"chunk_count", u32Field(1)}};
    const std::size_t header_size = encodeFields(fields).size();
    putRecord(out, fields, Bytes(4096 - header_size - 8, ' '));
  }

  std::vector<Connection> connections_;
  std::vector<Message> messages_;
};

// ---- message serialization (the inverse of ros_messages.h) ---------------------------

inline void putHeader(Bytes& out, const pcl_greenseg::RosHeader& header) {
  putU32(out, header.seq);
  putTime(out, header.stamp);
  putString(out, header.frame_id);
}

inline Bytes serialize(const pcl_greenseg::RosImage& image) {
  Bytes out;
  putHeader(out, image.header);
  putU32(out, image.height);
  putU32(out, image.width);
  putString(out, image.encoding);
  out.push_back(image.is_bigendian);
  putU32(out, image.step);
  putU32(out, static_cast<std::uint32_t>(image.data.size()));
  putBytes(out, image.data.data(), image.data.size());
  return out;
}

inline Bytes serialize(const pcl_greenseg::RosCameraInfo& info) {
  Bytes out;
  putHeader(out, info.header);
  putU32(out, info.height);
  putU32(out, info.width);
  putString(out, info.distortion_model);
  putU32(out, static_cast<std::uint32_t>(info.D.size()));
  for (double d : info.D) putF64(out, d);
  for (double k : info.K) putF64(out, k);
  for (double r : info.R) putF64(out, r);
  for (double p : info.P) putF64(out, p);
  putU32(out, info.binning_x);
  putU32(out, info.binning_y);
  putU32(out, info.roi.x_offset);
  putU32(out, info.roi.y_offset);
  putU32(out, info.roi.height);
  putU32(out, info.roi.width);
  out.push_back(info.roi.do_rectify ? 1 : 0);
  return out;
}

inline Bytes serializeFloat32(float value) {
  Bytes out;
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  putU32(out, bits);
  return out;
}

inline void writeFile(const std::string& path, const Bytes& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

inline Bytes readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// A fresh folder under /tmp for a test's bags, removed with them.
class TempDir {
 public:
  TempDir() {
    char pattern[] = "/tmp/pcl_greenseg_bag.XXXXXX";
    if (!mkdtemp(pattern)) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// Writes `bytes` to the file `name` in the folder; returns its path.
  std::string write(const std::string& name, const Bytes& bytes) const {
    const std::string path = (path_ / name).string();
    writeFile(path, bytes);
    return path;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace bag_test
