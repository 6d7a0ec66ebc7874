#include "pcl_greenseg/io/ros_bag_reader.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <set>

#include "bag_chunk_codec.h"
#include "bag_file.h"
#include "byte_cursor.h"

namespace pcl_greenseg {

namespace {

using detail::BagRecord;
using detail::BagRecordHeader;

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::size_t kMagicSize = sizeof(kMagic) - 1;

std::string at(std::uint64_t offset) { return " at offset " + std::to_string(offset); }

std::string inChunk(std::uint64_t record_offset, std::uint64_t chunk_offset) {
  return " at offset " + std::to_string(record_offset) + " of the chunk" + at(chunk_offset);
}

/// A connection record: `conn` and `topic` in the header, the rest in the data, which is
/// laid out as header fields too.
bool parseConnection(const BagRecordHeader& header, const std::uint8_t* data, std::size_t size,
                     BagConnection& out, std::string& error) {
  BagRecordHeader fields;
  if (!header.getU32("conn", out.id, error) || !header.getString("topic", out.topic, error) ||
      !fields.parse(data, size, error) || !fields.getString("type", out.type, error) ||
      !fields.getString("md5sum", out.md5sum, error) ||
      !fields.getString("message_definition", out.message_definition, error))
    return false;
  out.callerid = fields.stringOr("callerid", "");
  out.latching = fields.stringOr("latching", "0") == "1";
  return true;
}

}  // namespace

struct RosBagReader::State {
  detail::BagFile file;
  std::vector<BagConnection> connections;
  std::map<std::uint32_t, std::size_t> connection_index;
  /// Connections present in each chunk, by the chunk record's offset (from the chunk infos).
  std::map<std::uint64_t, std::set<std::uint32_t>> chunk_connections;
  std::map<std::uint32_t, std::uint64_t> message_counts;
  bool indexed = false;
  std::uint32_t conn_count = 0, chunk_count = 0;  ///< as the bag header states them

  std::uint64_t first_record = 0;  ///< after the bag header
  std::uint64_t data_end = 0;      ///< where the chunks end: the index, or the end of file
  /// Reported when iteration reaches data_end: why the index could not be used.
  std::string end_error;
  std::string damage;  ///< met by open() while collecting connections without an index

  // Iteration.
  std::set<std::uint32_t> wanted;  ///< empty: all
  bool deliver = true;             ///< false while open() only collects connections
  std::uint64_t next_record = 0;
  std::vector<std::uint8_t> compressed;
  std::vector<std::uint8_t> chunk;
  std::size_t chunk_position = 0;
  std::uint64_t chunk_offset = 0;
  bool finished = false;
  std::string failure;

  void addConnection(const BagConnection& connection) {
    if (connection_index.count(connection.id)) return;
    connection_index[connection.id] = connections.size();
    connections.push_back(connection);
  }

  bool readBagHeader(std::uint64_t& index_pos, std::string& error);
  bool readIndex(std::uint64_t index_pos, std::string& error);
  void restart();
  bool advance(BagMessage& message, std::string& error);
  bool nextInChunk(BagMessage& message, std::string& error, bool& found);
  bool loadChunk(const BagRecord& record, std::string& error);
};

bool RosBagReader::State::readBagHeader(std::uint64_t& index_pos, std::string& error) {
  BagRecord record;
  if (!file.readRecord(kMagicSize, record, error)) return false;
  std::string why;
  if (record.op != detail::kOpBagHeader) {
    why = "expected the bag header record (op 0x03), found op " + std::to_string(record.op);
  } else if (record.header.getU64("index_pos", index_pos, why) &&
             record.header.getU32("conn_count", conn_count, why) &&
             record.header.getU32("chunk_count", chunk_count, why)) {
    first_record = record.end();
    if (index_pos == 0 || index_pos >= first_record) return true;
    why = "index_pos " + std::to_string(index_pos) + " points into the bag header";
  }
  error = file.fail("corrupt bag header" + at(kMagicSize) + ": " + why);
  return false;
}

bool RosBagReader::State::readIndex(std::uint64_t index_pos, std::string& error) {
  std::vector<std::uint8_t> data;
  std::map<std::uint32_t, std::uint64_t> counts;
  std::uint32_t chunk_infos = 0;
  for (std::uint64_t offset = index_pos; offset < file.size();) {
    BagRecord record;
    if (!file.readRecord(offset, record, error) || !file.readData(record, data, error))
      return false;
    std::string why;
    if (record.op == detail::kOpConnection) {
      BagConnection connection;
      if (!parseConnection(record.header, data.data(), data.size(), connection, why)) {
        error = file.fail("corrupt connection record" + at(offset) + ": " + why);
        return false;
      }
      addConnection(connection);
    } else if (record.op == detail::kOpChunkInfo) {
      std::uint64_t chunk_pos = 0;
      std::uint32_t count = 0;
      if (!record.header.getU64("chunk_pos", chunk_pos, why) ||
          !record.header.getU32("count", count, why)) {
        error = file.fail("corrupt chunk info record" + at(offset) + ": " + why);
        return false;
      }
      if (std::uint64_t{count} * 8 != data.size()) {
        error = file.fail("corrupt chunk info record" + at(offset) + ": " + std::to_string(count) +
                          " connections in " + std::to_string(data.size()) + " bytes");
        return false;
      }
      ++chunk_infos;
      detail::ByteCursor cursor(data.data(), data.size());
      auto& present = chunk_connections[chunk_pos];
      for (std::uint32_t i = 0; i < count; ++i) {
        std::uint32_t id = 0, messages = 0;
        cursor.readU32(id);
        cursor.readU32(messages);
        present.insert(id);
        counts[id] += messages;
      }
    } else {
      error = file.fail("unexpected record (op " + std::to_string(record.op) + ") in the index" +
                        at(offset));
      return false;
    }
    offset = record.end();
  }
  // A file cut at a record boundary inside the index parses, but comes up short.
  if (connections.size() != conn_count || chunk_infos != chunk_count) {
    error = file.fail("incomplete index" + at(index_pos) + ": " +
                      std::to_string(connections.size()) + " connections and " +
                      std::to_string(chunk_infos) + " chunk infos, the bag header says " +
                      std::to_string(conn_count) + " and " + std::to_string(chunk_count));
    return false;
  }
  message_counts = counts;
  return true;
}

void RosBagReader::State::restart() {
  next_record = first_record;
  chunk.clear();
  chunk_position = 0;
  finished = false;
  failure.clear();
}

bool RosBagReader::State::loadChunk(const BagRecord& record, std::string& error) {
  std::string compression, why;
  std::uint32_t size = 0;
  if (!record.header.getString("compression", compression, why) ||
      !record.header.getU32("size", size, why)) {
    error = file.fail("corrupt chunk header" + at(record.offset) + ": " + why);
    return false;
  }
  if (!file.readData(record, compressed, error)) return false;
  if (!detail::decompressChunk(compression, compressed.data(), compressed.size(), size, chunk,
                               why)) {
    error = file.fail("chunk" + at(record.offset) + ": " + why);
    return false;
  }
  chunk_position = 0;
  chunk_offset = record.offset;
  return true;
}

bool RosBagReader::State::nextInChunk(BagMessage& message, std::string& error, bool& found) {
  found = false;
  while (chunk_position < chunk.size()) {
    BagRecord record;
    std::string why;
    const std::size_t offset = chunk_position;
    if (!detail::parseRecord(chunk.data(), chunk.size(), offset, record, why)) {
      // parseRecord names the in-chunk offset itself; add which chunk.
      error = file.fail(why + " in the chunk" + at(chunk_offset));
      return false;
    }
    chunk_position = record.end();
    const std::uint8_t* data = chunk.data() + record.data_offset;
    if (record.op == detail::kOpConnection) {
      BagConnection connection;
      if (!parseConnection(record.header, data, record.data_size, connection, why)) {
        error = file.fail("corrupt connection record" + inChunk(offset, chunk_offset) + ": " + why);
        return false;
      }
      addConnection(connection);
      continue;
    }
    if (record.op != detail::kOpMessageData) {
      error = file.fail("unexpected record (op " + std::to_string(record.op) + ")" +
                        inChunk(offset, chunk_offset));
      return false;
    }
    std::uint32_t id = 0;
    RosTime time;
    if (!record.header.getU32("conn", id, why) || !record.header.getTime("time", time, why)) {
      error = file.fail("corrupt message record" + inChunk(offset, chunk_offset) + ": " + why);
      return false;
    }
    if (!deliver || (!wanted.empty() && !wanted.count(id))) continue;
    message.connection = id;
    message.time = time;
    message.data = data;
    message.size = record.data_size;
    message.chunk_offset = chunk_offset;
    message.offset_in_chunk = offset;
    found = true;
    return true;
  }
  return true;
}

bool RosBagReader::State::advance(BagMessage& message, std::string& error) {
  error.clear();
  if (!failure.empty()) {
    error = failure;
    return false;
  }
  while (!finished) {
    bool found = false;
    if (!nextInChunk(message, error, found)) break;
    if (found) return true;
    if (next_record >= data_end) {
      finished = true;
      if (!end_error.empty()) error = end_error;
      break;
    }
    BagRecord record;
    if (!file.readRecord(next_record, record, error)) break;
    if (record.end() > data_end) {
      error = file.fail("record" + at(record.offset) + " runs into the index" + at(data_end));
      break;
    }
    next_record = record.end();
    if (record.op == detail::kOpChunk) {
      const auto present = chunk_connections.find(record.offset);
      const bool skip = !wanted.empty() && present != chunk_connections.end() &&
                        std::none_of(wanted.begin(), wanted.end(),
                                     [&](std::uint32_t id) { return present->second.count(id); });
      if (!skip && !loadChunk(record, error)) break;
    } else if (record.op != detail::kOpIndexData && record.op != detail::kOpConnection &&
               record.op != detail::kOpChunkInfo) {
      error =
          file.fail("unexpected record (op " + std::to_string(record.op) + ")" + at(record.offset));
      break;
    }
  }
  chunk.clear();
  chunk_position = 0;
  finished = true;
  failure = error;
  return false;
}

RosBagReader::RosBagReader() : state_(std::make_unique<State>()) {}
RosBagReader::~RosBagReader() = default;
RosBagReader::RosBagReader(RosBagReader&&) noexcept = default;
RosBagReader& RosBagReader::operator=(RosBagReader&&) noexcept = default;

bool RosBagReader::open(const std::string& path, std::string& error) {
  state_ = std::make_unique<State>();
  State& s = *state_;
  std::vector<std::uint8_t> magic;
  if (!s.file.open(path, error)) return false;
  if (s.file.size() < kMagicSize || !s.file.read(0, kMagicSize, magic, error) ||
      std::memcmp(magic.data(), kMagic, kMagicSize) != 0) {
    error = s.file.fail("not a ROS bag of format 2.0 (no \"#ROSBAG V2.0\" line at offset 0)");
    return false;
  }
  std::uint64_t index_pos = 0;
  if (!s.readBagHeader(index_pos, error)) return false;

  s.data_end = s.file.size();
  if (index_pos > s.file.size()) {
    s.end_error = s.file.fail("truncated file: it ends" + at(s.file.size()) +
                              " (its index was to start at " + std::to_string(index_pos) + ")");
  } else if (index_pos != 0) {
    s.data_end = index_pos;
    std::string index_error;
    s.indexed = s.readIndex(index_pos, index_error);
    if (!s.indexed) s.end_error = index_error;
  }
  if (!s.indexed) {
    // No usable index: the connection records inside the chunks are the only ones left.
    // Damage found here is found again, and reported, when the messages are read.
    s.connections.clear();
    s.connection_index.clear();
    s.chunk_connections.clear();
    s.message_counts.clear();
    s.restart();
    s.deliver = false;
    BagMessage ignored;
    s.advance(ignored, s.damage);
    s.deliver = true;
  }
  s.restart();
  return true;
}

const std::string& RosBagReader::path() const { return state_->file.path(); }

const std::vector<BagConnection>& RosBagReader::connections() const { return state_->connections; }

const BagConnection* RosBagReader::connection(std::uint32_t id) const {
  const auto it = state_->connection_index.find(id);
  return it == state_->connection_index.end() ? nullptr : &state_->connections[it->second];
}

std::uint64_t RosBagReader::messageCount(std::uint32_t id) const {
  const auto it = state_->message_counts.find(id);
  return it == state_->message_counts.end() ? 0 : it->second;
}

bool RosBagReader::hasIndex() const { return state_->indexed; }

const std::string& RosBagReader::damage() const { return state_->damage; }

void RosBagReader::rewind(const std::vector<std::uint32_t>& connection_ids) {
  state_->wanted = std::set<std::uint32_t>(connection_ids.begin(), connection_ids.end());
  state_->restart();
}

bool RosBagReader::next(BagMessage& message, std::string& error) {
  return state_->advance(message, error);
}

bool RosBagReader::forEachMessage(const std::function<bool(const BagMessage&)>& visitor,
                                  std::string& error,
                                  const std::vector<std::uint32_t>& connection_ids) {
  rewind(connection_ids);
  BagMessage message;
  while (next(message, error))
    if (!visitor(message)) return true;
  return error.empty();
}

}  // namespace pcl_greenseg
