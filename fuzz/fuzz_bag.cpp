// RealSense .bag recordings: RosBagReader (records, index, chunks, LZ4/BZ2 decompression;
// src/io/ros_bag_reader.cpp, src/bag_*.cpp) and RealSenseBag on top of it (streams,
// camera_info, depth frames; src/io/realsense_bag.cpp, src/io/ros_messages.cpp).

#include "fuzz_common.h"
#include "pcl_greenseg/io/realsense_bag.h"
#include "pcl_greenseg/io/ros_bag_reader.h"

namespace {

/// A damaged bag must end its messages with an error, never loop: a bound on the messages
/// of a file this size turns a loop into a crash libFuzzer reports.
void readAllMessages(const std::string& path, std::size_t size) {
  pcl_greenseg::RosBagReader reader;
  std::string error;
  if (!reader.open(path, error)) return;
  std::size_t messages = 0;
  pcl_greenseg::BagMessage message;
  while (reader.next(message, error)) {
    if (message.data == nullptr && message.size != 0) std::abort();
    if (++messages > size + 1) std::abort();
  }
  // A second pass restricted to the first connection goes through the index's skipping.
  if (!reader.connections().empty()) {
    reader.rewind({reader.connections().front().id});
    while (reader.next(message, error))
      if (message.connection != reader.connections().front().id) std::abort();
  }
}

void readDepthFrames(const std::string& path) {
  pcl_greenseg::RealSenseBag bag;
  std::string error;
  if (!bag.open(path, error)) return;
  if (!bag.intrinsics().validate().empty()) std::abort();
  bag.forEachDepthFrame(
      [](const pcl_greenseg::DepthFrame& frame) {
        if (frame.depth.size() != std::size_t{frame.width} * frame.height) std::abort();
        return true;
      },
      error);
  // Every other depth stream too: selecting one must fail cleanly or read it.
  for (std::size_t stream : bag.depthStreams()) {
    if (!bag.selectDepthStream(stream, error)) continue;
    pcl_greenseg::DepthFrame frame;
    while (bag.next(frame, error)) {
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = greenseg_fuzz::inputFile().write(data, size, "input.bag");
  readAllMessages(path, size);
  readDepthFrames(path);
  return 0;
}
