// Depth and colour TIFFs through loadDepthImage / loadColorImage (src/io/depth_image_io.cpp).
// Inputs without a TIFF byte-order mark get a little-endian one prepended, so that mutations
// stay in libtiff's directory and strip/tile readers.

#include <cstring>
#include <vector>

#include "fuzz_common.h"
#include "fuzz_image_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::uint8_t kLittle[4] = {'I', 'I', 42, 0};
  static const std::uint8_t kBig[4] = {'M', 'M', 0, 42};
  std::vector<std::uint8_t> bytes;
  if (size < 4 || (std::memcmp(data, kLittle, 4) != 0 && std::memcmp(data, kBig, 4) != 0))
    bytes.assign(kLittle, kLittle + 4);
  bytes.insert(bytes.end(), data, data + size);
  const std::string path = greenseg_fuzz::inputFile().write(bytes.data(), bytes.size());
  greenseg_fuzz::readImageBothWays(path);
  return 0;
}
