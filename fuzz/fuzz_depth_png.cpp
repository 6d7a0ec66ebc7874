// Depth and colour PNGs through loadDepthImage / loadColorImage (src/io/depth_image_io.cpp).
// Inputs without the PNG signature get it prepended, so that mutations stay in libpng's
// reader instead of ending at the signature check.

#include <cstring>
#include <vector>

#include "fuzz_common.h"
#include "fuzz_image_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<std::uint8_t> bytes;
  if (size < sizeof kSignature || std::memcmp(data, kSignature, sizeof kSignature) != 0)
    bytes.assign(kSignature, kSignature + sizeof kSignature);
  bytes.insert(bytes.end(), data, data + size);
  const std::string path = greenseg_fuzz::inputFile().write(bytes.data(), bytes.size());
  greenseg_fuzz::readImageBothWays(path);
  return 0;
}
