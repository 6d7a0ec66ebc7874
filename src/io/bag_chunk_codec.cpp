#include "bag_chunk_codec.h"

#include <algorithm>
#include <limits>
#include <memory>

#include <bzlib.h>
#include <lz4frame.h>

namespace pcl_greenseg {
namespace detail {

namespace {

/// First output allocation: enough for typical ratios, so most chunks never regrow.
std::size_t initialCapacity(std::size_t compressed, std::uint32_t expected) {
  const std::size_t guess = std::max<std::size_t>(std::size_t{1} << 16, compressed * 4);
  return std::min<std::size_t>(guess, expected);
}

/// Makes room for more output, doubling up to `expected`. False when the output is already
/// `expected` bytes: a decoder that still wants to write has more data than the header says.
bool grow(std::vector<std::uint8_t>& out, std::size_t used, std::uint32_t expected) {
  if (used >= expected) return false;
  const std::size_t doubled = std::max<std::size_t>(used * 2, std::size_t{1} << 16);
  out.resize(std::min<std::size_t>(doubled, expected));
  return true;
}

std::string tooLarge(std::uint32_t expected) {
  return "decompresses to more than the " + std::to_string(expected) + " bytes its header claims";
}

/// The output of a finished decoder must be exactly what the chunk header claims.
bool finish(const char* codec, std::size_t produced, std::uint32_t expected,
            std::vector<std::uint8_t>& out, std::string& error) {
  if (produced != expected) {
    error = std::string(codec) + " data decompresses to " + std::to_string(produced) +
            " bytes, its header claims " + std::to_string(expected);
    return false;
  }
  out.resize(produced);
  return true;
}

bool decompressLz4(const std::uint8_t* data, std::size_t size, std::uint32_t expected,
                   std::vector<std::uint8_t>& out, std::string& error) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
    error = "cannot create an LZ4 decompression context";
    return false;
  }
  const std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> context(
      raw, &LZ4F_freeDecompressionContext);
  out.resize(initialCapacity(size, expected));
  std::size_t consumed = 0, produced = 0;
  std::size_t hint = 1;  // LZ4F_decompress returns 0 exactly when a frame is complete
  // A one-byte spill past `expected` tells "exactly full" from "too much data".
  std::uint8_t spill = 0;
  while (consumed < size || hint != 0) {
    const bool full = produced == out.size() && !grow(out, produced, expected);
    std::size_t out_bytes = full ? 1 : out.size() - produced;
    std::size_t in_bytes = size - consumed;
    hint = LZ4F_decompress(context.get(), full ? &spill : out.data() + produced, &out_bytes,
                           in_bytes ? data + consumed : nullptr, &in_bytes, nullptr);
    if (LZ4F_isError(hint)) {
      error = std::string("corrupt LZ4 data: ") + LZ4F_getErrorName(hint);
      return false;
    }
    if (full && out_bytes > 0) {
      error = "LZ4 data " + tooLarge(expected);
      return false;
    }
    if (!full) produced += out_bytes;
    consumed += in_bytes;
    if (in_bytes == 0 && out_bytes == 0) {
      // No progress: the decoder waits for input that the chunk does not have.
      error = "truncated LZ4 data: the frame is incomplete";
      return false;
    }
  }
  return finish("LZ4", produced, expected, out, error);
}

bool decompressBz2(const std::uint8_t* data, std::size_t size, std::uint32_t expected,
                   std::vector<std::uint8_t>& out, std::string& error) {
  // bz_stream counts in unsigned int; a chunk's data length is a uint32 field already.
  if (size > std::numeric_limits<unsigned int>::max()) {
    error = "BZ2 data larger than 4 GiB";
    return false;
  }
  bz_stream stream{};
  if (BZ2_bzDecompressInit(&stream, 0, 0) != BZ_OK) {
    error = "cannot create a BZ2 decompression context";
    return false;
  }
  const std::unique_ptr<bz_stream, int (*)(bz_stream*)> guard(&stream, &BZ2_bzDecompressEnd);
  stream.next_in = const_cast<char*>(reinterpret_cast<const char*>(data));
  stream.avail_in = static_cast<unsigned int>(size);
  out.resize(initialCapacity(size, expected));
  std::size_t produced = 0;
  // A one-byte spill past `expected` tells "exactly full" from "too much data".
  char spill = 0;
  for (;;) {
    const bool full = produced == out.size() && !grow(out, produced, expected);
    stream.next_out = full ? &spill : reinterpret_cast<char*>(out.data() + produced);
    stream.avail_out = full ? 1u : static_cast<unsigned int>(out.size() - produced);
    const unsigned int before = stream.avail_out;
    const int status = BZ2_bzDecompress(&stream);
    const unsigned int written = before - stream.avail_out;
    if (full && written > 0) {
      error = "BZ2 data " + tooLarge(expected);
      return false;
    }
    if (!full) produced += written;
    if (status == BZ_STREAM_END) break;
    if (status != BZ_OK) {
      error = "corrupt BZ2 data (libbz2 error " + std::to_string(status) + ")";
      return false;
    }
    if (stream.avail_in == 0 && written == 0) {
      error = "truncated BZ2 data: the stream is incomplete";
      return false;
    }
  }
  return finish("BZ2", produced, expected, out, error);
}

}  // namespace

bool decompressChunk(const std::string& compression, const std::uint8_t* data, std::size_t size,
                     std::uint32_t uncompressed_size, std::vector<std::uint8_t>& out,
                     std::string& error) {
  if (uncompressed_size > kMaxChunkBytes) {
    error = "chunk claims " + std::to_string(uncompressed_size) +
            " bytes uncompressed, more than the reader's limit of " +
            std::to_string(kMaxChunkBytes >> 20) + " MiB";
    return false;
  }
  if (compression == "none") {
    if (size != uncompressed_size) {
      error = "uncompressed chunk holds " + std::to_string(size) + " bytes, its header claims " +
              std::to_string(uncompressed_size);
      return false;
    }
    out.assign(data, data + size);
    return true;
  }
  if (compression == "lz4") return decompressLz4(data, size, uncompressed_size, out, error);
  if (compression == "bz2") return decompressBz2(data, size, uncompressed_size, out, error);
  error = "unknown chunk compression '" + compression + "' (known: none, lz4, bz2)";
  return false;
}

}  // namespace detail
}  // namespace pcl_greenseg
