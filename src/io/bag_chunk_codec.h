#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pcl_greenseg {
namespace detail {

/// The largest uncompressed chunk a bag may claim. rosbag writes chunks of 768 KiB by
/// default and librealsense's recorder about 1 MiB (the D435 fixture's are 0.75 MiB); a
/// BZ2 stream of a few hundred bytes can expand to gigabytes, so a claim beyond this is
/// refused before anything is decoded.
constexpr std::uint32_t kMaxChunkBytes = std::uint32_t{256} << 20;  // 256 MiB

/// Decompresses the data of a bag chunk record: `compression` is the chunk header's
/// "none", "lz4" (the LZ4 frame format, as ROS's roslz4 writes it) or "bz2", and
/// `uncompressed_size` its "size" field, which the output must match exactly.
///
/// The output grows only as the decoder really produces bytes, and never past
/// `uncompressed_size`: a corrupt size field (4 GiB claimed by a few bytes of data) costs
/// what the data decodes to, not what the header claims.
/// Returns false with a one-line `error` (no file name) on an unknown compression, corrupt
/// or truncated data, a size mismatch, or a claim above kMaxChunkBytes.
bool decompressChunk(const std::string& compression, const std::uint8_t* data, std::size_t size,
                     std::uint32_t uncompressed_size, std::vector<std::uint8_t>& out,
                     std::string& error);

}  // namespace detail
}  // namespace pcl_greenseg
