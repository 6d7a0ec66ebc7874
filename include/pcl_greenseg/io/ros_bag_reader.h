#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pcl_greenseg/io/ros_time.h"

namespace pcl_greenseg {

/// One connection of a bag: a topic as one publisher wrote it.
struct BagConnection {
  std::uint32_t id = 0;
  std::string topic;
  std::string type;    ///< e.g. "sensor_msgs/Image"
  std::string md5sum;  ///< of the message definition: identifies the serialized layout
  std::string message_definition;
  std::string callerid;  ///< empty when the bag does not record it
  bool latching = false;
};

/// One message as RosBagReader delivers it. `data` points into the reader's chunk buffer:
/// it stays valid until the next call of next(), rewind() or open().
struct BagMessage {
  std::uint32_t connection = 0;
  RosTime time;  ///< the time the recorder stamped on the message record
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::uint64_t chunk_offset = 0;     ///< file offset of the chunk record holding it
  std::uint64_t offset_in_chunk = 0;  ///< offset of its record in the decompressed chunk
};

/// Reads ROS1 bag files of format 2.0 ("#ROSBAG V2.0") without ROS: the connections, and the
/// messages in file order (the order they were recorded in), one chunk in memory at a time.
/// Chunks may be uncompressed, LZ4 (frame format) or BZ2 compressed.
///
/// Damage is reported, never trusted: every length is checked against what the file (or the
/// decompressed chunk) holds before anything is allocated, and every error is one line
/// "<path>: <what> at offset <n>". A bag whose index is missing or damaged (a truncated
/// recording) is still read: the connections are then collected from the chunks, the
/// messages before the damage are delivered, and the damage is the error that ends them.
class RosBagReader {
 public:
  RosBagReader();
  ~RosBagReader();
  RosBagReader(RosBagReader&&) noexcept;
  RosBagReader& operator=(RosBagReader&&) noexcept;

  /// Checks the magic and the bag header, then reads the index (connections, chunk list).
  /// Fails only when the file cannot be a readable bag (unreadable, wrong magic or version,
  /// damaged bag header); later damage is reported by next().
  bool open(const std::string& path, std::string& error);

  const std::string& path() const;
  const std::vector<BagConnection>& connections() const;
  /// nullptr when the bag has no connection `id`.
  const BagConnection* connection(std::uint32_t id) const;
  /// Messages of connection `id` according to the index; 0 when the bag has no usable index.
  std::uint64_t messageCount(std::uint32_t id) const;
  /// False when the index was missing or damaged and the connections come from the chunks.
  bool hasIndex() const;
  /// Without a usable index, open() collects the connections by reading the chunks; this is
  /// the damage that stopped it (empty when there was none). Connections recorded after it
  /// are unknown; next() reports the same damage when it gets there.
  const std::string& damage() const;

  /// Restarts at the first message; only messages of `connection_ids` are delivered (all when
  /// empty), and chunks the index says hold none of them are skipped without decompressing.
  void rewind(const std::vector<std::uint32_t>& connection_ids = {});

  /// The next message in file order. Returns false at the end (`error` empty) or on damage
  /// (`error` set; every later call returns the same error).
  bool next(BagMessage& message, std::string& error);

  /// rewind(connection_ids), then `visitor` for each message until it returns false or the
  /// messages end. Returns false with `error` on damage, after the messages before it.
  bool forEachMessage(const std::function<bool(const BagMessage&)>& visitor, std::string& error,
                      const std::vector<std::uint32_t>& connection_ids = {});

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace pcl_greenseg
