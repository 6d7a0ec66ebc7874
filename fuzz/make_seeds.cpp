// Writes the seed corpora of the fuzz targets (fuzz/corpus/<target>/) from the real data:
// small crops of the real depth and colour images, PCD frames and the D435 recording,
// re-encoded in every variant the readers support, plus the first bytes of real files.
// Usage: fuzz_make_seeds REPO_DIR OUT_DIR (scripts/fuzz.sh -seeds runs it); reads REPO_DIR/data.

#include <png.h>
#include <tiffio.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <pcl/io/pcd_io.h>

#include "bag_test_writer.h"
#include "pcl_greenseg/io/depth_image_io.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "pcl_greenseg/io/realsense_bag.h"
#include "pcl_greenseg/io/ros_bag_reader.h"
#include "pcl_greenseg/io/ros_messages.h"

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

namespace {

fs::path g_out;

void check(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error(what);
}

void save(const std::string& target, const std::string& name, const Bytes& bytes) {
  fs::create_directories(g_out / target);
  bag_test::writeFile((g_out / target / name).string(), bytes);
}

void saveText(const std::string& target, const std::string& name, const std::string& text) {
  save(target, name, Bytes(text.begin(), text.end()));
}

void copyHead(const std::string& target, const std::string& name, const fs::path& from,
              std::size_t bytes) {
  Bytes all = bag_test::readFile(from.string());
  check(!all.empty(), "cannot read " + from.string());
  if (all.size() > bytes) all.resize(bytes);
  save(target, name, all);
}

Bytes fileBytes(const fs::path& path) {
  Bytes bytes = bag_test::readFile(path.string());
  check(!bytes.empty(), "cannot read " + path.string());
  std::error_code ignored;
  fs::remove(path, ignored);
  return bytes;
}

template <typename T>
std::vector<T> crop(const std::vector<T>& pixels, std::uint32_t width, std::uint32_t channels,
                    std::uint32_t u0, std::uint32_t v0, std::uint32_t w, std::uint32_t h) {
  std::vector<T> out;
  for (std::uint32_t v = v0; v < v0 + h; ++v)
    for (std::uint32_t u = u0; u < u0 + w; ++u)
      for (std::uint32_t c = 0; c < channels; ++c)
        out.push_back(pixels[(std::size_t{v} * width + u) * channels + c]);
  return out;
}

// ---- PNG ------------------------------------------------------------------------------

Bytes writePng(const void* pixels, std::uint32_t w, std::uint32_t h, int bit_depth, int color_type,
               int channels, bool interlaced) {
  const fs::path path = g_out / "tmp.png";
  FILE* file = std::fopen(path.c_str(), "wb");
  check(file != nullptr, "cannot write " + path.string());
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) throw std::runtime_error("libpng write failed");
  png_init_io(png, file);
  png_set_IHDR(png, info, w, h, bit_depth, color_type,
               interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (bit_depth == 16) png_set_swap(png);  // rows are native little-endian uint16
  const std::size_t row_bytes = std::size_t{w} * channels * (bit_depth / 8);
  std::vector<png_bytep> rows(h);
  for (std::uint32_t v = 0; v < h; ++v)
    rows[v] = const_cast<png_bytep>(static_cast<const png_byte*>(pixels) + v * row_bytes);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(file);
  return fileBytes(path);
}

void pngSeeds(const fs::path& bundled) {
  const std::pair<const char*, const char*> depths[] = {
      {"realsense_d435/Depth_0_0_z16.png", "d435"},
      {"rgbd/tum_office_depth.png", "tum"},
      {"rgbd/nyu_dining_rawdepth.png", "nyu"}};
  for (const auto& [file, name] : depths) {
    pcl_greenseg::DepthImage image;
    std::string error;
    check(pcl_greenseg::loadDepthImage((bundled / file).string(), image, error), error);
    const auto pixels = crop(image.data, image.width, 1, image.width / 2, image.height / 2, 24, 18);
    save("depth_png", std::string(name) + "_24x18.png",
         writePng(pixels.data(), 24, 18, 16, PNG_COLOR_TYPE_GRAY, 1, false));
    save("depth_png", std::string(name) + "_24x18_adam7.png",
         writePng(pixels.data(), 24, 18, 16, PNG_COLOR_TYPE_GRAY, 1, true));
  }
  pcl_greenseg::ColorImage color;
  std::string error;
  check(pcl_greenseg::loadColorImage((bundled / "realsense_d435/Color_0_0_rgb.png").string(), color,
                                     error),
        error);
  const auto rgb = crop(color.rgb, color.width, 3, color.width / 2, color.height / 2, 16, 12);
  save("depth_png", "d435_color_16x12.png",
       writePng(rgb.data(), 16, 12, 8, PNG_COLOR_TYPE_RGB, 3, false));
  std::vector<std::uint8_t> grey;
  for (std::size_t i = 0; i < rgb.size(); i += 3) grey.push_back(rgb[i + 1]);
  save("depth_png", "d435_grey8_16x12.png",
       writePng(grey.data(), 16, 12, 8, PNG_COLOR_TYPE_GRAY, 1, false));
  copyHead("depth_png", "tum_depth_head1k.png", bundled / "rgbd/tum_office_depth.png", 1024);
}

// ---- TIFF -----------------------------------------------------------------------------

Bytes writeTiff(const void* pixels, std::uint32_t w, std::uint32_t h, int bits, int samples,
                int compression, std::uint32_t tile) {
  const fs::path path = g_out / "tmp.tiff";
  TIFF* tiff = TIFFOpen(path.c_str(), "w");
  check(tiff != nullptr, "cannot write " + path.string());
  TIFFSetField(tiff, TIFFTAG_IMAGEWIDTH, w);
  TIFFSetField(tiff, TIFFTAG_IMAGELENGTH, h);
  TIFFSetField(tiff, TIFFTAG_BITSPERSAMPLE, bits);
  TIFFSetField(tiff, TIFFTAG_SAMPLESPERPIXEL, samples);
  TIFFSetField(tiff, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT);
  TIFFSetField(tiff, TIFFTAG_PHOTOMETRIC, samples == 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK);
  TIFFSetField(tiff, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  TIFFSetField(tiff, TIFFTAG_COMPRESSION, compression);
  const std::size_t pixel_bytes = std::size_t(samples) * bits / 8;
  const auto* bytes = static_cast<const std::uint8_t*>(pixels);
  if (tile != 0) {
    TIFFSetField(tiff, TIFFTAG_TILEWIDTH, tile);
    TIFFSetField(tiff, TIFFTAG_TILELENGTH, tile);
    std::vector<std::uint8_t> buffer(tile * tile * pixel_bytes);
    for (std::uint32_t y = 0; y < h; y += tile)
      for (std::uint32_t x = 0; x < w; x += tile) {
        std::fill(buffer.begin(), buffer.end(), 0);
        for (std::uint32_t v = 0; v < tile && y + v < h; ++v)
          for (std::uint32_t u = 0; u < tile && x + u < w; ++u)
            std::memcpy(&buffer[(v * tile + u) * pixel_bytes],
                        bytes + ((y + v) * std::size_t{w} + x + u) * pixel_bytes, pixel_bytes);
        check(TIFFWriteTile(tiff, buffer.data(), x, y, 0, 0) >= 0, "TIFFWriteTile");
      }
  } else {
    TIFFSetField(tiff, TIFFTAG_ROWSPERSTRIP, 4);
    for (std::uint32_t v = 0; v < h; ++v)
      check(TIFFWriteScanline(tiff, const_cast<std::uint8_t*>(bytes + v * w * pixel_bytes), v) >= 0,
            "TIFFWriteScanline");
  }
  TIFFClose(tiff);
  return fileBytes(path);
}

void tiffSeeds(const fs::path& bundled) {
  const fs::path folder = bundled / "pcl_floor/tiff";
  const std::string base = (folder / "frame_20121214T142255.814212").string();
  pcl_greenseg::DepthImage depth;
  std::string error;
  check(pcl_greenseg::loadDepthImage(base + "_depth.tiff", depth, error), error);
  const auto pixels = crop(depth.data, depth.width, 1, depth.width / 2, depth.height / 2, 24, 18);
  const std::pair<int, const char*> codecs[] = {{COMPRESSION_NONE, "none"},
                                                {COMPRESSION_LZW, "lzw"},
                                                {COMPRESSION_ADOBE_DEFLATE, "deflate"},
                                                {COMPRESSION_PACKBITS, "packbits"}};
  for (const auto& [codec, name] : codecs)
    save("depth_tiff", std::string("pcl_floor_24x18_") + name + ".tiff",
         writeTiff(pixels.data(), 24, 18, 16, 1, codec, 0));
  save("depth_tiff", "pcl_floor_24x18_tiled.tiff",
       writeTiff(pixels.data(), 24, 18, 16, 1, COMPRESSION_NONE, 16));
  pcl_greenseg::ColorImage color;
  check(pcl_greenseg::loadColorImage(base + "_rgb.tiff", color, error), error);
  const auto rgb = crop(color.rgb, color.width, 3, color.width / 2, color.height / 2, 16, 12);
  save("depth_tiff", "pcl_floor_rgb_16x12.tiff",
       writeTiff(rgb.data(), 16, 12, 8, 3, COMPRESSION_NONE, 0));
  copyHead("depth_tiff", "pcl_floor_depth_head1k.tiff", base + "_depth.tiff", 1024);
}

// ---- text formats ---------------------------------------------------------------------

void textSeeds(const fs::path& bundled, const fs::path& repo) {
  for (const char* file : {"intrinsics_cape_ir.json", "intrinsics_d435_640x480.json",
                           "intrinsics_nyu_crop.json", "intrinsics_tum_fr1.json"})
    copyHead("intrinsics", file, repo / "config" / file, 4096);
  copyHead("intrinsics", "pcl_floor_intrinsics.xml", bundled / "pcl_floor/tiff/intrinsics.xml",
           4096);
  copyHead("intrinsics", "cape_tunnel_calib.xml", bundled / "rgbd/cape_tunnel_calib.xml", 4096);
  // ROS camera_info YAML with the D435's values (config/intrinsics_d435_640x480.json).
  saveText("intrinsics", "d435_camera_info.yaml",
           "image_width: 640\nimage_height: 480\ncamera_name: depth\n"
           "camera_matrix: {rows: 3, cols: 3, data: [384.6, 0, 319.6, 0, 384.6, 238.9, 0, 0, 1]}\n"
           "distortion_model: plumb_bob\n"
           "distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}\n"
           "depth_scale: 0.001\n");

  for (const char* file :
       {"data/realsense_d435/extrinsics_paper_mount.yaml", "data/rgbd/tum_office.extrinsics.yaml",
        "data/rgbd/nyu_dining.extrinsics.yaml", "config/extrinsics_mosd_nominal.yaml",
        "data/mosd/extrinsics_calibrated.txt", "data/pcl_floor/extrinsics_estimated.txt"})
    copyHead("extrinsics", fs::path(file).filename().string(), repo / file, 4096);
  saveText("extrinsics", "xyz_rpy.txt", "0,0,0.59,0,38.5,0");
  saveText("extrinsics", "matrix12.txt",
           "0.004584,-0.600485,0.799623,0,-0.999971,-0.007634,0,0,0.006104,-0.7996,-0.600502,"
           "0.612619");

  copyHead("parameters", "greenseg_default.yaml", repo / "config/greenseg_default.yaml", 8192);
  saveText("parameters", "flow_style.yaml",
           "{max_surface_height: 0.12, max_incline: 30, seed_rule: closest, search: kdtree}\n");
}

// ---- PCD ------------------------------------------------------------------------------

void pcdSeeds(const fs::path& repo) {
  pcl_greenseg::PCDCloud frame;
  std::string error;
  check(pcl_greenseg::loadPCD((repo / "data/mosd_learn0_160x120.pcd").string(), frame, error),
        error);
  pcl::PointCloud<pcl::PointXYZRGBL> full, small;
  pcl::fromPCLPointCloud2(frame.blob, full);
  for (std::uint32_t v = 60; v < 72; ++v)
    for (std::uint32_t u = 72; u < 88; ++u) small.push_back(full.at(u, v));
  small.width = 16;
  small.height = 12;
  pcl::PCDWriter writer;
  const fs::path path = g_out / "tmp.pcd";
  check(writer.writeASCII(path.string(), small) == 0, "PCD write");
  save("pcd", "mosd_16x12_ascii.pcd", fileBytes(path));
  check(writer.writeBinary(path.string(), small) == 0, "PCD write");
  save("pcd", "mosd_16x12_binary.pcd", fileBytes(path));
  check(writer.writeBinaryCompressed(path.string(), small) == 0, "PCD write");
  save("pcd", "mosd_16x12_compressed.pcd", fileBytes(path));
  pcl::PointCloud<pcl::PointXYZ> xyz;
  for (std::size_t i = 0; i < full.size(); i += 401)
    xyz.push_back({full[i].x, full[i].y, full[i].z});
  check(writer.writeASCII(path.string(), xyz) == 0, "PCD write");
  save("pcd", "mosd_xyz_unorganized_ascii.pcd", fileBytes(path));
  copyHead("pcd", "learn0_head1k.pcd", repo / "data/mosd/learn0.pcd", 1024);
}

// ---- pipeline -------------------------------------------------------------------------

void putF32(Bytes& out, float value) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  bag_test::putU32(out, bits);
}

void pipelineSeeds(const fs::path& repo) {
  pcl_greenseg::PCDCloud frame;
  std::string error;
  check(pcl_greenseg::loadPCD((repo / "data/mosd/learn0.pcd").string(), frame, error), error);
  pcl::PointCloud<pcl::PointXYZL> full;
  check(pcl_greenseg::toXYZL(frame.blob, full, error), error);
  // Every 4th pixel of a 256 x 192 window of the table and its objects: 64 x 48 points,
  // dense enough for r = 5 cm neighbourhoods.
  std::vector<pcl::PointXYZL> points;
  for (std::uint32_t v = 240; v < 432; v += 4)
    for (std::uint32_t u = 192; u < 448; u += 4) points.push_back(full.at(u, v));
  const char* const methods[] = {"greenseg", "base", "column_scan", "sac_plane", "multiplane"};
  for (int method = 0; method < 5; ++method) {
    for (int encoding : {0, 1}) {
      if (encoding == 1 && method != 0) continue;
      Bytes out = {static_cast<std::uint8_t>(method), 0,
                   static_cast<std::uint8_t>(0x01 | 0x02 | encoding << 3), 0};
      bag_test::putU32(out, 64 | 48u << 16);
      // The nominal mOSD mount (config/extrinsics_mosd_nominal.yaml): 0.59 m, 38.5 deg down.
      for (float value : {0.0f, 0.0f, 0.59f, 0.0f, 38.5f, 0.0f}) putF32(out, value);
      for (const pcl::PointXYZL& p : points) {
        if (encoding == 0) {
          putF32(out, p.x), putF32(out, p.y), putF32(out, p.z);
        } else {
          for (float c : {p.x, p.y, p.z}) {
            const auto mm = static_cast<std::int16_t>(std::isfinite(c) ? c * 1000.0f : 0.0f);
            out.push_back(static_cast<std::uint8_t>(mm & 0xff));
            out.push_back(static_cast<std::uint8_t>((mm >> 8) & 0xff));
          }
        }
      }
      save("pipeline",
           std::string("learn0_64x48_") + methods[method] + (encoding ? "_mm" : "") + ".bin", out);
    }
  }
  // Unorganized kd-tree search, and the hostile-value table.
  Bytes kdtree = {0, 2, 0x02, 0, 0, 0, 0, 0};
  for (float value : {0.0f, 0.0f, 0.59f, 0.0f, 38.5f, 0.0f}) putF32(kdtree, value);
  for (std::size_t i = 0; i < points.size(); i += 2)
    putF32(kdtree, points[i].x), putF32(kdtree, points[i].y), putF32(kdtree, points[i].z);
  save("pipeline", "learn0_unorganized_kdtree.bin", kdtree);
  Bytes hostile = {0, 0, 0x01 | 0x02 | 2 << 3, 0, 8, 0, 8, 0};
  for (float value : {0.0f, 0.0f, 0.59f, 0.0f, 38.5f, 0.0f}) putF32(hostile, value);
  for (int i = 0; i < 64; ++i) hostile.push_back(static_cast<std::uint8_t>(i * 7));
  save("pipeline", "hostile_values_8x8.bin", hostile);
}

// ---- bags -----------------------------------------------------------------------------

void bagSeeds(const fs::path& bundled) {
  const std::string real = (bundled / "realsense_d435/single_depth_color_640x480.bag").string();
  pcl_greenseg::RealSenseBag bag;
  std::string error;
  check(bag.open(real, error), error);
  const pcl_greenseg::RealSenseStream& stream = bag.depthStream();
  const pcl_greenseg::RosBagReader& reader = bag.bag();
  // The real connections of the depth image, its camera_info and its "Depth Units" option.
  const std::string prefix =
      "/device_" + std::to_string(stream.device) + "/sensor_" + std::to_string(stream.sensor) + "/";
  std::vector<const pcl_greenseg::BagConnection*> used;
  for (const pcl_greenseg::BagConnection& c : reader.connections())
    if (c.id == stream.image_connection || c.id == stream.camera_info_connection ||
        c.topic == prefix + "option/Depth Units/value")
      used.push_back(&c);
  // The first message of each, with the image cropped to 16 x 12 and camera_info to match.
  pcl_greenseg::RosBagReader copy;
  check(copy.open(real, error), error);
  std::map<std::uint32_t, Bytes> first;
  pcl_greenseg::BagMessage message;
  while (copy.next(message, error))
    if (!first.count(message.connection))
      first[message.connection] = Bytes(message.data, message.data + message.size);
  pcl_greenseg::DepthFrame frame;
  check(bag.next(frame, error), error);
  pcl_greenseg::RosImage image;
  image.header.frame_id = "0";
  image.height = 12;
  image.width = 16;
  image.encoding = "mono16";
  image.step = 32;
  const auto pixels = crop(frame.depth, frame.width, 1, frame.width / 2, frame.height / 2, 16, 12);
  image.data.resize(pixels.size() * 2);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    image.data[2 * i] = static_cast<std::uint8_t>(pixels[i] & 0xff);
    image.data[2 * i + 1] = static_cast<std::uint8_t>(pixels[i] >> 8);
  }
  pcl_greenseg::RosCameraInfo info;
  std::string why;
  check(pcl_greenseg::parseCameraInfo(first.at(stream.camera_info_connection).data(),
                                      first.at(stream.camera_info_connection).size(), info, why),
        why);
  const double scale = 16.0 / info.width;
  info.width = 16;
  info.height = 12;
  for (int i : {0, 2, 4, 5}) info.K[i] *= scale;
  for (int i : {0, 2, 5, 6}) info.P[i] *= scale;

  bag_test::BagWriter writer;
  for (const pcl_greenseg::BagConnection* c : used)
    writer.addConnection({c->id, c->topic, c->type, c->md5sum, c->message_definition});
  for (const pcl_greenseg::BagConnection* c : used) {
    if (c->id == stream.image_connection || c->id == stream.camera_info_connection) continue;
    writer.addMessage(c->id, {1, 0}, first.at(c->id));
  }
  writer.addMessage(stream.camera_info_connection, {1, 0}, bag_test::serialize(info));
  writer.addMessage(stream.image_connection, {1, 1000}, bag_test::serialize(image));
  image.header.seq = 1;
  writer.addMessage(stream.image_connection, {1, 34000000}, bag_test::serialize(image));
  for (const char* codec : {"none", "lz4", "bz2"}) {
    const Bytes small = writer.build(codec);
    save("bag", std::string("d435_16x12_") + codec + ".bag", small);
  }
  copyHead("bag", "d435_head8k.bag", real, 8192);

  // Chunk seeds: byte 0 codec, bytes 1-4 the uncompressed size, then the chunk data (the
  // small bag's messages as one uncompressed chunk payload).
  Bytes payload = bag_test::serialize(image);
  const Bytes cam = bag_test::serialize(info);
  payload.insert(payload.end(), cam.begin(), cam.end());
  const char* const codecs[] = {"none", "lz4", "bz2"};
  for (std::uint8_t codec = 0; codec < 3; ++codec) {
    Bytes out = {codec};
    bag_test::putU32(out, static_cast<std::uint32_t>(payload.size()));
    const Bytes packed = bag_test::compress(codecs[codec], payload);
    out.insert(out.end(), packed.begin(), packed.end());
    save("bag_chunk", std::string("d435_messages_") + codecs[codec] + ".bin", out);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: fuzz_make_seeds REPO_DIR OUT_DIR\n";
    return 2;
  }
  try {
    const fs::path repo = argv[1], bundled = repo / "data";
    g_out = argv[2];
    fs::create_directories(g_out);
    pngSeeds(bundled);
    tiffSeeds(bundled);
    textSeeds(bundled, repo);
    pcdSeeds(repo);
    pipelineSeeds(repo);
    bagSeeds(bundled);
  } catch (const std::exception& e) {
    std::cerr << "fuzz_make_seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
