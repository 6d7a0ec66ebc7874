// Chunk decompression alone (src/io/bag_chunk_codec.cpp), where a whole bag would spend most
// mutations on record framing: byte 0 picks none / lz4 / bz2, bytes 1-4 are the chunk
// header's "size" field (little-endian), the rest is the chunk's data.

#include <cstdint>
#include <string>
#include <vector>

#include "bag_chunk_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 5) return 0;
  static const char* const kCodecs[] = {"none", "lz4", "bz2", "zstd"};
  const std::string codec = kCodecs[data[0] % 4];
  const std::uint32_t claimed = std::uint32_t{data[1]} | std::uint32_t{data[2]} << 8 |
                                std::uint32_t{data[3]} << 16 | std::uint32_t{data[4]} << 24;
  std::vector<std::uint8_t> out;
  std::string error;
  if (pcl_greenseg::detail::decompressChunk(codec, data + 5, size - 5, claimed, out, error) &&
      out.size() != claimed)
    std::abort();
  return 0;
}
