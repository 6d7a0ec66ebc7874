#include <gtest/gtest.h>
#include <sys/resource.h>

#include <map>
#include <string>
#include <vector>

#include "bag_test_writer.h"
#include "pcl_greenseg/io/ros_bag_reader.h"
#include "pcl_greenseg/io/ros_messages.h"

using bag_test::Bytes;
using pcl_greenseg::BagConnection;
using pcl_greenseg::BagMessage;
using pcl_greenseg::RosBagReader;

namespace {

const std::string kRealBag =
    std::string(PCL_GREENSEG_TEST_DATA_DIR) + "/realsense_d435/single_depth_color_640x480.bag";
const std::string kDepthTopic = "/device_0/sensor_0/Depth_0/image/data";
/// The fixture's layout, as its records say: two LZ4 chunks and 135 messages.
constexpr std::uint64_t kFirstChunk = 4117;
constexpr std::uint64_t kSecondChunk = 756751;
constexpr std::size_t kMessages = 135;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

struct Delivered {
  std::vector<BagMessage> messages;
  std::vector<Bytes> data;
  std::string error;
  bool opened = false;
};

/// Opens `path` and reads every message; the data is copied (it lives only until next()).
Delivered readAll(const std::string& path) {
  Delivered out;
  RosBagReader reader;
  out.opened = reader.open(path, out.error);
  if (!out.opened) return out;
  BagMessage message;
  while (reader.next(message, out.error)) {
    out.messages.push_back(message);
    out.data.emplace_back(message.data, message.data + message.size);
  }
  return out;
}

/// The end of the record at `offset` of `bag`: where a chunk's bytes stop.
std::uint64_t recordEnd(const Bytes& bag, std::uint64_t offset) {
  auto u32 = [&](std::uint64_t at) {
    return std::uint32_t(bag[at]) | std::uint32_t(bag[at + 1]) << 8 |
           std::uint32_t(bag[at + 2]) << 16 | std::uint32_t(bag[at + 3]) << 24;
  };
  const std::uint64_t data_len_at = offset + 4 + u32(offset);
  return data_len_at + 4 + u32(data_len_at);
}

void patchU32(Bytes& bag, std::uint64_t offset, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) bag[offset + i] = static_cast<std::uint8_t>(value >> (8 * i));
}

std::uint64_t find(const Bytes& bag, const std::string& text, std::uint64_t from) {
  const auto it = std::search(bag.begin() + from, bag.end(), text.begin(), text.end());
  return static_cast<std::uint64_t>(it - bag.begin());
}

class RosBagFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    real_ = bag_test::readFile(kRealBag);
    ASSERT_EQ(real_.size(), 1034082u) << kRealBag;
  }
  std::string write(const std::string& name, const Bytes& bytes) { return dir_.write(name, bytes); }

  bag_test::TempDir dir_;
  Bytes real_;
};

Bytes bigMessage() {
  Bytes big(300000);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<std::uint8_t>((i * 7) / 13);
  return big;
}

/// A small bag with two connections and a few messages, some larger than a default
/// LZ4 block, so the decoders run more than one step.
bag_test::BagWriter smallBag() {
  bag_test::BagWriter writer;
  writer.addConnection(
      {3, "/a", "std_msgs/Float32", pcl_greenseg::ros_md5::kFloat32, "float32 data"});
  writer.addConnection({7, "/b", "std_msgs/String", pcl_greenseg::ros_md5::kString, "string data"});
  writer.addMessage(3, {1, 2}, bag_test::serializeFloat32(0.25f));
  writer.addMessage(7, {1, 5}, bigMessage());
  writer.addMessage(3, {2, 0}, bag_test::serializeFloat32(-1.5f));
  return writer;
}

}  // namespace

TEST(RosBagReader, RealBagConnections) {
  RosBagReader reader;
  std::string error;
  ASSERT_TRUE(reader.open(kRealBag, error)) << error;
  EXPECT_TRUE(reader.hasIndex());
  ASSERT_EQ(reader.connections().size(), 70u);
  std::map<std::uint32_t, int> ids;
  for (const BagConnection& connection : reader.connections()) {
    ++ids[connection.id];
    EXPECT_EQ(reader.connection(connection.id), &connection);
    EXPECT_FALSE(connection.topic.empty());
    EXPECT_EQ(connection.md5sum.size(), 32u) << connection.topic;
  }
  EXPECT_EQ(ids.size(), 70u);
  EXPECT_EQ(reader.connection(1000), nullptr);

  const BagConnection* depth = nullptr;
  for (const BagConnection& connection : reader.connections())
    if (connection.topic == kDepthTopic) depth = &connection;
  ASSERT_NE(depth, nullptr);
  EXPECT_EQ(depth->type, "sensor_msgs/Image");
  EXPECT_EQ(depth->md5sum, pcl_greenseg::ros_md5::kImage);
  EXPECT_TRUE(contains(depth->message_definition, "uint8[] data"));
  EXPECT_EQ(reader.messageCount(depth->id), 2u);
}

TEST(RosBagReader, RealBagMessagesMatchTheIndex) {
  const Delivered all = readAll(kRealBag);
  ASSERT_TRUE(all.opened) << all.error;
  EXPECT_EQ(all.error, "");
  ASSERT_EQ(all.messages.size(), kMessages);

  RosBagReader reader;
  std::string error;
  ASSERT_TRUE(reader.open(kRealBag, error));
  std::map<std::uint32_t, std::uint64_t> counts;
  std::map<std::uint64_t, int> chunks;
  for (const BagMessage& message : all.messages) {
    ++counts[message.connection];
    ++chunks[message.chunk_offset];
  }
  for (const BagConnection& connection : reader.connections())
    EXPECT_EQ(counts[connection.id], reader.messageCount(connection.id)) << connection.topic;
  ASSERT_EQ(chunks.size(), 2u);
  EXPECT_EQ(chunks.begin()->first, kFirstChunk);
  EXPECT_EQ(chunks.rbegin()->first, kSecondChunk);
  // The SDK writes /file_version (std_msgs/UInt32) first: this recording is version 3.
  EXPECT_EQ(reader.connection(all.messages[0].connection)->topic, "/file_version");
  EXPECT_EQ(all.data[0], (Bytes{3, 0, 0, 0}));
}

TEST_F(RosBagFiles, FilterDeliversOnlyTheWantedConnectionAndSkipsChunks) {
  RosBagReader reader;
  std::string error;
  ASSERT_TRUE(reader.open(kRealBag, error)) << error;
  std::uint32_t depth = 0, version = 0;
  for (const BagConnection& connection : reader.connections()) {
    if (connection.topic == kDepthTopic) depth = connection.id;
    if (connection.topic == "/file_version") version = connection.id;
  }
  std::vector<BagMessage> seen;
  ASSERT_TRUE(reader.forEachMessage(
      [&](const BagMessage& message) {
        seen.push_back(message);
        return true;
      },
      error, {depth}));
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].chunk_offset, kFirstChunk);
  EXPECT_EQ(seen[1].chunk_offset, kSecondChunk);
  EXPECT_EQ(seen[0].size, 614444u);  // header + 640 * 480 * 2 bytes

  // /file_version lives in the first chunk only: the second is never decompressed, so a
  // corrupt second chunk goes unnoticed by this filter.
  Bytes damaged = real_;
  const std::uint64_t data_at = recordEnd(damaged, kSecondChunk) - 1000;
  for (int i = 0; i < 64; ++i) damaged[data_at + i] ^= 0x5a;
  RosBagReader skipping;
  ASSERT_TRUE(skipping.open(write("skip.bag", damaged), error)) << error;
  int versions = 0;
  EXPECT_TRUE(skipping.forEachMessage([&](const BagMessage&) { return ++versions, true; }, error,
                                      {version}))
      << error;
  EXPECT_EQ(versions, 1);
  EXPECT_FALSE(skipping.forEachMessage([](const BagMessage&) { return true; }, error));
  EXPECT_TRUE(contains(error, "chunk at offset 756751: corrupt LZ4 data")) << error;

  // A visitor that returns false stops the iteration, which is no error.
  int visited = 0;
  EXPECT_TRUE(reader.forEachMessage([&](const BagMessage&) { return ++visited < 3; }, error));
  EXPECT_EQ(visited, 3);
}

TEST_F(RosBagFiles, HandWrittenBagsRoundTripInEveryCompression) {
  for (const std::string compression : {"none", "bz2", "lz4"}) {
    SCOPED_TRACE(compression);
    const std::string path = write(compression + ".bag", smallBag().build(compression));
    RosBagReader reader;
    std::string error;
    ASSERT_TRUE(reader.open(path, error)) << error;
    ASSERT_EQ(reader.connections().size(), 2u);
    const BagConnection* b = reader.connection(7);
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(b->topic, "/b");
    EXPECT_EQ(b->type, "std_msgs/String");
    EXPECT_EQ(b->message_definition, "string data");
    EXPECT_EQ(reader.messageCount(3), 2u);

    const Delivered all = readAll(path);
    ASSERT_EQ(all.error, "");
    ASSERT_EQ(all.messages.size(), 3u);
    EXPECT_EQ(all.messages[0].connection, 3u);
    EXPECT_EQ(all.messages[0].time, (pcl_greenseg::RosTime{1, 2}));
    EXPECT_EQ(all.data[0], bag_test::serializeFloat32(0.25f));
    EXPECT_EQ(all.messages[1].connection, 7u);
    EXPECT_EQ(all.data[1], bigMessage());
    EXPECT_EQ(all.data[2], bag_test::serializeFloat32(-1.5f));
  }
}

TEST_F(RosBagFiles, TruncatedBagsDeliverWhatPrecedesTheCutThenOneError) {
  const Delivered full = readAll(kRealBag);
  ASSERT_EQ(full.messages.size(), kMessages);
  const std::uint64_t first_end = recordEnd(real_, kFirstChunk);
  const std::uint64_t second_end = recordEnd(real_, kSecondChunk);
  std::vector<std::uint64_t> cuts = {0,
                                     5,
                                     13,
                                     20,
                                     4000,
                                     kFirstChunk,
                                     kFirstChunk + 3,
                                     kFirstChunk + 60,
                                     first_end - 1,
                                     first_end,
                                     kSecondChunk,
                                     kSecondChunk + 200000,
                                     second_end,
                                     0x0f38b9 /* index */,
                                     0x0f38b9 + 10,
                                     real_.size() - 1};
  for (std::uint64_t cut = 1; cut < real_.size(); cut += 40009) cuts.push_back(cut);
  for (const std::uint64_t cut : cuts) {
    SCOPED_TRACE("cut at " + std::to_string(cut));
    const std::string path =
        write("cut.bag", Bytes(real_.begin(), real_.begin() + static_cast<std::ptrdiff_t>(cut)));
    const Delivered got = readAll(path);
    ASSERT_FALSE(got.error.empty());
    EXPECT_EQ(got.error.find('\n'), std::string::npos) << got.error;
    EXPECT_EQ(got.error.rfind(path + ": ", 0), 0u) << got.error;
    EXPECT_TRUE(contains(got.error, "offset")) << got.error;
    if (cut < 4117) {
      EXPECT_FALSE(got.opened);  // not even the bag header is whole
      continue;
    }
    EXPECT_TRUE(got.opened) << got.error;
    // Every message of a chunk wholly before the cut, in order, byte for byte.
    std::size_t expected = 0;
    for (const BagMessage& message : full.messages)
      if (recordEnd(real_, message.chunk_offset) <= cut) ++expected;
    ASSERT_EQ(got.messages.size(), expected) << got.error;
    for (std::size_t i = 0; i < expected; ++i) {
      EXPECT_EQ(got.messages[i].connection, full.messages[i].connection);
      EXPECT_EQ(got.data[i], full.data[i]);
    }
    // The error names a record at or before the cut, or the cut itself.
    const std::size_t number_at = got.error.rfind("offset ") + 7;
    EXPECT_LE(std::stoull(got.error.substr(number_at)), cut) << got.error;
    if (cut > kSecondChunk && cut < second_end) {
      EXPECT_TRUE(contains(got.error, "truncated record at offset 756751")) << got.error;
    }
    if (cut == kSecondChunk) {
      EXPECT_TRUE(contains(got.error,
                           "truncated file: it ends at offset 756751 (its index was "
                           "to start at 997561)"))
          << got.error;
    }
  }
}

TEST_F(RosBagFiles, WrongMagicAndNonBagsAreRejectedAtOpen) {
  Bytes old = real_;
  std::copy_n("#ROSBAG V1.2\n", 13, old.begin());
  std::vector<std::pair<std::string, Bytes>> cases = {
      {"old.bag", old},
      {"empty.bag", {}},
      {"text.bag", Bytes{'h', 'e', 'l', 'l', 'o', '\n'}},
      {"magic_only.bag", Bytes(real_.begin(), real_.begin() + 13)}};
  for (const auto& [name, bytes] : cases) {
    SCOPED_TRACE(name);
    RosBagReader reader;
    std::string error;
    const std::string path = write(name, bytes);
    EXPECT_FALSE(reader.open(path, error));
    EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
    EXPECT_TRUE(contains(error, "offset")) << error;
  }
  RosBagReader reader;
  std::string error;
  EXPECT_FALSE(reader.open((dir_.path() / "missing.bag").string(), error));
  EXPECT_TRUE(contains(error, "missing.bag: cannot open")) << error;
  EXPECT_FALSE(reader.open(dir_.path().string(), error));
  EXPECT_TRUE(contains(error, "not a regular file")) << error;
}

TEST_F(RosBagFiles, UnknownCompressionIsAnErrorAfterTheEarlierChunks) {
  Bytes patched = real_;
  const std::uint64_t at = find(patched, "compression=lz4", kSecondChunk);
  ASSERT_LT(at, kSecondChunk + 64);
  std::copy_n("xz9", 3, patched.begin() + static_cast<std::ptrdiff_t>(at + 12));
  const Delivered got = readAll(write("xz9.bag", patched));
  EXPECT_EQ(got.messages.size(), 93u);  // those of the first chunk
  EXPECT_TRUE(contains(got.error, "chunk at offset 756751: unknown chunk compression 'xz9'"))
      << got.error;

  // Hand-written: the only chunk has a name no reader knows.
  const Delivered alone = readAll(write("zstd.bag", smallBag().build("zstd")));
  EXPECT_TRUE(alone.messages.empty());
  EXPECT_TRUE(contains(alone.error, "unknown chunk compression 'zstd'")) << alone.error;
}

TEST_F(RosBagFiles, CorruptLz4DataIsAnError) {
  // The LZ4 frame starts right after the chunk's data_len: break its magic number...
  Bytes bad_magic = real_;
  const std::uint64_t frame_at = find(real_, std::string("\x04\x22\x4d\x18", 4), kFirstChunk);
  ASSERT_LT(frame_at, kFirstChunk + 64);
  bad_magic[frame_at] = 0x05;
  const Delivered magic = readAll(write("lz4_magic.bag", bad_magic));
  EXPECT_TRUE(magic.messages.empty());
  EXPECT_TRUE(contains(magic.error, "chunk at offset 4117: corrupt LZ4 data")) << magic.error;

  // ... or scramble bytes in the middle of the compressed data (the frame has a content
  // checksum, so even a decodable scramble is caught).
  for (const std::uint64_t offset : {std::uint64_t{20000}, std::uint64_t{400000}}) {
    Bytes scrambled = real_;
    for (int i = 0; i < 32; ++i) scrambled[offset + i] ^= 0xa5;
    const Delivered got = readAll(write("lz4_scrambled.bag", scrambled));
    EXPECT_TRUE(contains(got.error, "chunk at offset 4117")) << got.error;
    EXPECT_TRUE(got.messages.empty());
  }
}

TEST_F(RosBagFiles, HugeLengthsAreErrorsNotAllocations) {
  struct Case {
    std::string name;
    std::uint64_t offset;
    std::string expected;
  };
  // Chunk 1: header_len, then (after its 40 header bytes) data_len; and its "size" field.
  const std::uint64_t size_field = find(real_, "size=", kFirstChunk) + 5;
  const std::vector<Case> cases = {
      {"header_len", kFirstChunk, "truncated record at offset 4117 (header of 4294967040"},
      {"data_len", kFirstChunk + 4 + 40, "truncated record at offset 4117 (data of 4294967040"},
      {"size", size_field,
       "chunk at offset 4117: chunk claims 4294967040 bytes uncompressed, more than the "
       "reader's limit of 256 MiB"},
      {"index header_len", 0x0f38b9, "offset 997561"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Bytes patched = real_;
    patchU32(patched, c.offset, 0xffffff00u);
    const Delivered got = readAll(write("huge.bag", patched));
    EXPECT_TRUE(contains(got.error, c.expected)) << got.error;
  }
  // Every case together never held more than a few chunks: no 4 GiB buffer was made.
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  EXPECT_LT(usage.ru_maxrss, 512 * 1024) << "peak RSS in KiB";
}

TEST_F(RosBagFiles, DamagedIndexFallsBackToTheChunks) {
  // Overwrite the op of the first index record: the index is unusable, but every chunk is
  // intact, so all messages are delivered before the index damage is reported.
  Bytes patched = real_;
  const std::uint64_t index_op = find(real_, std::string("op=\x07", 4), 0x0f38b9);
  patched[index_op + 3] = 0x09;
  const std::string path = write("bad_index.bag", patched);
  RosBagReader reader;
  std::string error;
  ASSERT_TRUE(reader.open(path, error)) << error;
  EXPECT_FALSE(reader.hasIndex());
  EXPECT_EQ(reader.connections().size(), 70u);  // collected from the chunks
  const Delivered got = readAll(path);
  EXPECT_EQ(got.messages.size(), kMessages);
  EXPECT_TRUE(contains(got.error, "unexpected record (op 9) in the index at offset 997561"))
      << got.error;
}

TEST_F(RosBagFiles, UnindexedBagIsReadFromItsChunks) {
  // index_pos = 0 is what rosbag leaves in a recording it could not close.
  Bytes patched = real_;
  const std::uint64_t index_pos = find(real_, "index_pos=", 13) + 10;
  for (int i = 0; i < 8; ++i) patched[index_pos + i] = 0;
  const std::string path = write("unindexed.bag", patched);
  RosBagReader reader;
  std::string error;
  ASSERT_TRUE(reader.open(path, error)) << error;
  EXPECT_FALSE(reader.hasIndex());
  EXPECT_EQ(reader.connections().size(), 70u);
  const Delivered got = readAll(path);
  EXPECT_EQ(got.error, "");
  EXPECT_EQ(got.messages.size(), kMessages);
}

TEST_F(RosBagFiles, ChunkSizeMismatchAndCorruptBz2AreErrors) {
  for (const std::string compression : {"bz2", "lz4", "none"}) {
    SCOPED_TRACE(compression);
    const Bytes good = smallBag().build(compression);
    const std::uint64_t size_at = find(good, "size=", kFirstChunk) + 5;
    const std::uint32_t size = std::uint32_t(good[size_at]) |
                               std::uint32_t(good[size_at + 1]) << 8 |
                               std::uint32_t(good[size_at + 2]) << 16;
    const std::string name = compression == "none" ? "uncompressed chunk holds "
                                                   : (compression == "bz2" ? "BZ2" : "LZ4") +
                                                         std::string(" data decompresses to ");
    for (const std::uint32_t claimed : {size - 1, size + 1}) {
      Bytes patched = good;
      patchU32(patched, size_at, claimed);
      const Delivered got = readAll(write("size.bag", patched));
      EXPECT_TRUE(got.messages.empty());
      EXPECT_TRUE(contains(got.error, "chunk at offset 4109: " + name)) << got.error;
      EXPECT_TRUE(contains(got.error, std::to_string(claimed))) << got.error;
    }
  }
  // A claim beyond the reader's chunk limit is refused before decoding (a BZ2 bomb of a few
  // hundred bytes would otherwise fill that much memory).
  for (const std::string compression : {"bz2", "lz4", "none"}) {
    SCOPED_TRACE(compression);
    Bytes huge = smallBag().build(compression);
    patchU32(huge, find(huge, "size=", kFirstChunk) + 5, (std::uint32_t{256} << 20) + 1);
    const Delivered got = readAll(write("huge.bag", huge));
    EXPECT_TRUE(got.messages.empty());
    EXPECT_TRUE(contains(got.error,
                         "chunk at offset 4109: chunk claims 268435457 bytes "
                         "uncompressed, more than the reader's limit of 256 MiB"))
        << got.error;
  }
  Bytes scrambled = smallBag().build("bz2");
  for (std::size_t i = 0; i < 16; ++i) scrambled[4109 + 100 + i] ^= 0x3c;
  const Delivered got = readAll(write("bz2.bag", scrambled));
  EXPECT_TRUE(got.messages.empty());
  EXPECT_TRUE(contains(got.error, "chunk at offset 4109: corrupt BZ2 data")) << got.error;
}
