// GreenSegPipeline::compute on clouds decoded from the input, every -method and search:
//   byte 0      method (greenseg, base, column_scan, sac_plane, organized_multiplane)
//   byte 1      search (auto, organized, kdtree)
//   byte 2      bit 0 organized, bit 1 extrinsics from bytes 8-31, bit 2 width x height
//               that disagrees with the point count, bits 3-4 point encoding (below),
//               bit 5 seed rule closest, bit 6 GPF, bit 7 base_link heights
//   byte 3      bit 0 range distances, bit 1 max_step 0.02, bit 2 no d_min
//   bytes 4-7   width, height (uint16 little-endian) of an organized cloud
//   bytes 8-31  x y z roll pitch yaw, float32 [m, deg]: camera -> base_link (Eq. 1)
//   then points: encoding 0 float32 x y z; 1 int16 x y z in mm; 2 one byte per point,
//   an index into a table of hostile values (NaN, Inf, 1e30, 0, ...) used for all of x y z;
//   3 int8 x y z in cm.
// At most 4096 points keep one run in the milliseconds. The only exceptions a caller must
// expect are the documented ones: std::runtime_error for a cloud the method or search cannot
// take; anything else escapes and libFuzzer reports it.

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "fuzz_common.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"

namespace {

constexpr std::size_t kHeaderBytes = 32;
constexpr std::size_t kMaxPoints = 4096;

float readFloat(const std::uint8_t* bytes) {
  float value = 0.0f;
  std::memcpy(&value, bytes, sizeof value);
  return value;
}

std::uint16_t readU16(const std::uint8_t* bytes) {
  return static_cast<std::uint16_t>(bytes[0] | bytes[1] << 8);
}

float hostile(std::uint8_t index) {
  static const float kValues[] = {0.0f,
                                  -0.0f,
                                  std::numeric_limits<float>::quiet_NaN(),
                                  std::numeric_limits<float>::infinity(),
                                  -std::numeric_limits<float>::infinity(),
                                  1e30f,
                                  -1e30f,
                                  std::numeric_limits<float>::max(),
                                  std::numeric_limits<float>::lowest(),
                                  std::numeric_limits<float>::denorm_min(),
                                  1e-30f,
                                  0.5f,
                                  1.0f,
                                  -1.0f,
                                  2.9f,
                                  1e6f};
  return kValues[index % (sizeof kValues / sizeof kValues[0])];
}

void decodePoints(const std::uint8_t* data, std::size_t size, int encoding,
                  pcl::PointCloud<pcl::PointXYZ>& cloud) {
  const std::size_t stride = encoding == 0 ? 12 : encoding == 1 ? 6 : encoding == 2 ? 1 : 3;
  const std::size_t count = std::min(size / stride, kMaxPoints);
  cloud.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t* p = data + i * stride;
    pcl::PointXYZ& out = cloud[i];
    if (encoding == 0) {
      out.x = readFloat(p), out.y = readFloat(p + 4), out.z = readFloat(p + 8);
    } else if (encoding == 1) {
      out.x = static_cast<std::int16_t>(readU16(p)) * 0.001f;
      out.y = static_cast<std::int16_t>(readU16(p + 2)) * 0.001f;
      out.z = static_cast<std::int16_t>(readU16(p + 4)) * 0.001f;
    } else if (encoding == 2) {
      out.x = out.y = out.z = hostile(p[0]);
    } else {
      out.x = static_cast<std::int8_t>(p[0]) * 0.01f;
      out.y = static_cast<std::int8_t>(p[1]) * 0.01f;
      out.z = static_cast<std::int8_t>(p[2]) * 0.01f;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < kHeaderBytes) return 0;
  static const pcl_greenseg::Method kMethods[] = {
      pcl_greenseg::Method::kGreenSeg, pcl_greenseg::Method::kBase,
      pcl_greenseg::Method::kColumnScan, pcl_greenseg::Method::kSacPlane,
      pcl_greenseg::Method::kOrganizedMultiPlane};
  static const pcl_greenseg::SearchMethod kSearches[] = {pcl_greenseg::SearchMethod::kAuto,
                                                         pcl_greenseg::SearchMethod::kOrganized,
                                                         pcl_greenseg::SearchMethod::kKdTree};
  const std::uint8_t flags = data[2], options = data[3];

  pcl_greenseg::GreenSegParameters p;
  p.search = kSearches[data[1] % 3];
  if (flags & 0x20) p.seed_rule = pcl_greenseg::SeedRule::kClosest;
  if (flags & 0x40) p.plane_method = pcl_greenseg::PlaneMethod::kGpf;
  if (flags & 0x80) p.height_reference = pcl_greenseg::HeightReference::kBaseLink;
  if (options & 0x01) p.distance_reference = pcl_greenseg::DistanceReference::kRange;
  if (options & 0x02) p.max_step = 0.02;
  if (options & 0x04) p.radial_min_distance = 0.0;
  p.ransac_iterations = 50;  // fewer hypotheses: the same code, ten times the runs
  static pcl_greenseg::GreenSegPipeline pipeline;  // buffers reused frame to frame, as a batch
  pipeline.setParameters(p);
  pipeline.setMethod(kMethods[data[0] % 5]);

  float mount[6];
  bool finite = true;
  for (int i = 0; i < 6; ++i) {
    mount[i] = readFloat(data + 8 + 4 * i);
    finite = finite && std::isfinite(mount[i]) && std::fabs(mount[i]) < 1e4f;
  }
  // The tools only pass rotations (parseXyzRpy and validateRotation refuse the rest).
  if ((flags & 0x02) && finite)
    pipeline.setExtrinsics(
        pcl_greenseg::fromXyzRpy(mount[0], mount[1], mount[2], mount[3], mount[4], mount[5])
            .cast<float>());
  else
    pipeline.clearExtrinsics();

  pcl::PointCloud<pcl::PointXYZ> cloud;
  decodePoints(data + kHeaderBytes, size - kHeaderBytes, (flags >> 3) & 3, cloud);
  const std::size_t n = cloud.size();
  if (flags & 0x01) {
    std::uint32_t width = readU16(data + 4), height = readU16(data + 6);
    if (!(flags & 0x04)) {
      width = std::max<std::uint32_t>(1, std::min<std::uint32_t>(width, n));
      height = n == 0 ? 0 : static_cast<std::uint32_t>(n / width);
      cloud.resize(std::size_t{width} * height);
    }
    cloud.width = width;
    cloud.height = height;
  } else if (flags & 0x04) {
    cloud.width = readU16(data + 4);
    cloud.height = 1;
  }
  cloud.is_dense = false;

  pcl_greenseg::GreenSegResult result;
  try {
    pipeline.compute(cloud, result);
  } catch (const std::runtime_error&) {
    return 0;
  }
  if (result.cloud->size() != cloud.size()) std::abort();
  return 0;
}
