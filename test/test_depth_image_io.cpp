#include <gtest/gtest.h>
#include <png.h>
#include <tiffio.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "pcl_greenseg/io/depth_image_io.h"
#include "temp_folder.h"

namespace fs = std::filesystem;
using pcl_greenseg::ColorImage;
using pcl_greenseg::DepthImage;
using pcl_greenseg::loadColorImage;
using pcl_greenseg::loadDepthImage;

namespace {

const std::string kData = PCL_GREENSEG_TEST_DATA_DIR;
const std::string kD435Depth = kData + "/realsense_d435/Depth_0_0_z16.png";
const std::string kD435Color = kData + "/realsense_d435/Color_0_0_rgb.png";
const std::string kPclFloorTiff = kData + "/pcl_floor/tiff/frame_20121214T142255.814212";

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string fileBytes(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

/// Rows of a PNG as libpng takes them: `bytes` holds height rows of equal length.
void writePng(const std::string& path, std::uint32_t width, std::uint32_t height, int bit_depth,
              int color_type, const std::vector<std::uint8_t>& bytes) {
  FILE* file = std::fopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, file);
  png_set_IHDR(png, info, width, height, bit_depth, color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::size_t row_bytes = bytes.size() / height;
  for (std::uint32_t v = 0; v < height; ++v)
    png_write_row(png, const_cast<png_bytep>(bytes.data() + v * row_bytes));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(file);
}

/// A 16-bit greyscale PNG of `values` (written big-endian, as PNG stores samples).
void writeDepthPng(const std::string& path, std::uint32_t width, std::uint32_t height,
                   const std::vector<std::uint16_t>& values) {
  std::vector<std::uint8_t> bytes;
  for (std::uint16_t value : values) {
    bytes.push_back(static_cast<std::uint8_t>(value >> 8));
    bytes.push_back(static_cast<std::uint8_t>(value & 0xff));
  }
  writePng(path, width, height, 16, PNG_COLOR_TYPE_GRAY, bytes);
}

struct TiffLayout {
  std::uint16_t bits = 16;
  std::uint16_t samples = 1;
  std::uint16_t compression = COMPRESSION_NONE;
  bool tiled = false;
  bool big_endian = false;
};

/// A TIFF of width x height pixels with `layout`, samples taken from `bytes` (native order).
void writeTiff(const std::string& path, std::uint32_t width, std::uint32_t height,
               const TiffLayout& layout, const std::vector<std::uint8_t>& bytes) {
  TIFF* tiff = TIFFOpen(path.c_str(), layout.big_endian ? "wb" : "wl");
  ASSERT_NE(tiff, nullptr);
  TIFFSetField(tiff, TIFFTAG_IMAGEWIDTH, width);
  TIFFSetField(tiff, TIFFTAG_IMAGELENGTH, height);
  TIFFSetField(tiff, TIFFTAG_BITSPERSAMPLE, layout.bits);
  TIFFSetField(tiff, TIFFTAG_SAMPLESPERPIXEL, layout.samples);
  TIFFSetField(tiff, TIFFTAG_PHOTOMETRIC,
               layout.samples == 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK);
  TIFFSetField(tiff, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  TIFFSetField(tiff, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT);
  TIFFSetField(tiff, TIFFTAG_COMPRESSION, layout.compression);
  const std::size_t pixel_bytes = std::size_t{layout.bits} / 8 * layout.samples;
  const std::size_t row_bytes = pixel_bytes * width;
  if (layout.tiled) {
    const std::uint32_t tile = 16;
    TIFFSetField(tiff, TIFFTAG_TILEWIDTH, tile);
    TIFFSetField(tiff, TIFFTAG_TILELENGTH, tile);
    std::vector<std::uint8_t> buffer(tile * tile * pixel_bytes);
    for (std::uint32_t y = 0; y < height; y += tile) {
      for (std::uint32_t x = 0; x < width; x += tile) {
        std::fill(buffer.begin(), buffer.end(), 0);
        for (std::uint32_t r = 0; r < tile && y + r < height; ++r) {
          const std::size_t columns = std::min(tile, width - x);
          std::copy_n(bytes.data() + (y + r) * row_bytes + x * pixel_bytes, columns * pixel_bytes,
                      buffer.data() + r * tile * pixel_bytes);
        }
        ASSERT_GE(TIFFWriteTile(tiff, buffer.data(), x, y, 0, 0), 0);
      }
    }
  } else {
    TIFFSetField(tiff, TIFFTAG_ROWSPERSTRIP, 7U);
    for (std::uint32_t v = 0; v < height && !bytes.empty(); ++v) {
      ASSERT_EQ(
          TIFFWriteScanline(tiff, const_cast<std::uint8_t*>(bytes.data() + v * row_bytes), v, 0),
          1);
    }
  }
  TIFFClose(tiff);
}

std::vector<std::uint8_t> asBytes(const std::vector<std::uint16_t>& values) {
  std::vector<std::uint8_t> bytes(values.size() * 2);
  std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

/// Every value a 16-bit sample can take somewhere, in an image whose sides are not multiples
/// of the strip or tile size.
std::vector<std::uint16_t> pattern(std::uint32_t width, std::uint32_t height) {
  std::vector<std::uint16_t> values(std::size_t{width} * height);
  for (std::size_t i = 0; i < values.size(); ++i)
    values[i] = static_cast<std::uint16_t>(i * 40503U + (i >> 3));
  values[0] = 0;
  values[1] = 0xffff;
  values[2] = 0x0102;  // byte order shows
  return values;
}

/// PackBits as literal runs only: a valid, if unhelpful, encoding.
std::string packBits(const std::vector<std::uint16_t>& values) {
  std::string strip;
  const std::vector<std::uint8_t> raw = asBytes(values);
  for (std::size_t at = 0; at < raw.size(); at += 128) {
    const std::size_t run = std::min<std::size_t>(128, raw.size() - at);
    strip += static_cast<char>(run - 1);  // a literal run of `run` bytes
    strip.append(reinterpret_cast<const char*>(raw.data() + at), run);
  }
  return strip;
}

/// A little-endian 16-bit greyscale TIFF written by hand, its directory before the pixels
/// (libtiff writes it after them), one strip holding `strip` (already encoded).
std::string handMadeTiff(std::uint32_t width, std::uint32_t height, std::uint16_t compression,
                         const std::string& strip) {
  std::string out = std::string("II*\0", 4);
  const auto u16 = [&out](std::uint32_t v) {
    out += static_cast<char>(v & 0xff);
    out += static_cast<char>((v >> 8) & 0xff);
  };
  const auto u32 = [&u16](std::uint32_t v) {
    u16(v & 0xffff);
    u16(v >> 16);
  };
  u32(8);  // the directory follows the header
  const std::uint32_t entries = 9;
  const std::uint32_t data_offset = 8 + 2 + entries * 12 + 4;
  const std::uint32_t tags[entries][3] = {// tag, type (3 SHORT, 4 LONG), value
                                          {256, 4, width},
                                          {257, 4, height},
                                          {258, 3, 16},
                                          {259, 3, compression},
                                          {262, 3, PHOTOMETRIC_MINISBLACK},
                                          {273, 4, data_offset},
                                          {277, 3, 1},
                                          {278, 4, height},
                                          {279, 4, static_cast<std::uint32_t>(strip.size())}};
  u16(entries);
  for (const auto& tag : tags) {
    u16(tag[0]);
    u16(tag[1]);
    u32(1);
    if (tag[1] == 3) {
      u16(tag[2]);
      u16(0);
    } else {
      u32(tag[2]);
    }
  }
  u32(0);  // no next directory
  return out + strip;
}

/// CRC-32 of PNG chunks (ISO 3309), for hand-edited headers.
std::uint32_t crc32(const std::string& bytes) {
  std::uint32_t crc = 0xffffffffU;
  for (unsigned char byte : bytes) {
    crc ^= byte;
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xedb88320U & (0U - (crc & 1U)));
  }
  return ~crc;
}

void putBigEndian(std::string& bytes, std::size_t at, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) bytes[at + i] = static_cast<char>((value >> (24 - 8 * i)) & 0xff);
}

class DepthImages : public pcl_greenseg::test::TempFolderTest {
 protected:
  /// Loading fails with one line naming the file and containing `part`; the image is kept.
  void depthFails(const std::string& file, const std::string& part) const {
    DepthImage image;
    image.width = 7;
    std::string error;
    EXPECT_FALSE(loadDepthImage(file, image, error)) << file;
    EXPECT_EQ(image.width, 7U);
    EXPECT_EQ(error.rfind(file + ": ", 0), 0U) << error;
    EXPECT_FALSE(contains(error, "\n")) << error;
    EXPECT_TRUE(contains(error, part)) << "'" << part << "' not in: " << error;
  }

  void colorFails(const std::string& file, const std::string& part) const {
    ColorImage image;
    std::string error;
    EXPECT_FALSE(loadColorImage(file, image, error)) << file;
    EXPECT_EQ(error.rfind(file + ": ", 0), 0U) << error;
    EXPECT_FALSE(contains(error, "\n")) << error;
    EXPECT_TRUE(contains(error, part)) << "'" << part << "' not in: " << error;
  }
};

}  // namespace

TEST_F(DepthImages, RealDepthPngs) {
  struct Expected {
    std::string file;
    std::uint32_t width, height;
    double metres_per_unit;
  };
  const Expected expected[] = {
      {kD435Depth, 640, 480, 0.001},
      {kData + "/rgbd/tum_office_depth.png", 640, 480, 1.0 / 5000.0},
      {kData + "/rgbd/nyu_dining_rawdepth.png", 560, 425, 0.001},
      {kData + "/rgbd/cape_tunnel_depth.png", 640, 480, 0.001},
  };
  for (const Expected& e : expected) {
    DepthImage image;
    std::string error;
    ASSERT_TRUE(loadDepthImage(e.file, image, error)) << error;
    EXPECT_EQ(image.width, e.width) << e.file;
    EXPECT_EQ(image.height, e.height) << e.file;
    ASSERT_EQ(image.data.size(), std::size_t{e.width} * e.height);
    // Real indoor scenes: most pixels valid, the median 0.5 to 8 m in the sensor's units (a
    // byte-order mistake would put it beyond 10 m or below 1 cm).
    std::vector<std::uint16_t> valid;
    std::copy_if(image.data.begin(), image.data.end(), std::back_inserter(valid),
                 [](std::uint16_t d) { return d != 0; });
    EXPECT_GT(valid.size(), image.data.size() / 2) << e.file;
    std::nth_element(valid.begin(), valid.begin() + valid.size() / 2, valid.end());
    const double median_m = valid[valid.size() / 2] * e.metres_per_unit;
    EXPECT_GT(median_m, 0.5) << e.file;
    EXPECT_LT(median_m, 8.0) << e.file;
  }
}

TEST_F(DepthImages, PclFloorTiffs) {
  for (const char* frame : {"frame_20121214T142255.814212", "frame_20121214T142256.068683",
                            "frame_20121214T142256.332395"}) {
    const std::string file = kData + "/pcl_floor/tiff/" + frame + "_depth.tiff";
    DepthImage image;
    std::string error;
    ASSERT_TRUE(loadDepthImage(file, image, error)) << error;
    EXPECT_EQ(image.width, 640U);
    EXPECT_EQ(image.height, 480U);
    const auto valid =
        std::count_if(image.data.begin(), image.data.end(), [](std::uint16_t d) { return d != 0; });
    EXPECT_GT(valid, 640 * 480 / 2) << file;
    EXPECT_LT(*std::max_element(image.data.begin(), image.data.end()), 10000) << file;  // mm
  }
}

TEST_F(DepthImages, PngSamplesExactly) {
  const std::vector<std::uint16_t> values = pattern(37, 23);
  writeDepthPng(path("d.png"), 37, 23, values);
  DepthImage image;
  std::string error;
  ASSERT_TRUE(loadDepthImage(path("d.png"), image, error)) << error;
  EXPECT_EQ(image.width, 37U);
  EXPECT_EQ(image.height, 23U);
  EXPECT_EQ(image.data, values);
}

TEST_F(DepthImages, TiffSamplesExactly) {
  const std::vector<std::uint16_t> values = pattern(37, 23);
  for (bool tiled : {false, true}) {
    for (bool big_endian : {false, true}) {
      for (std::uint16_t compression :
           {std::uint16_t{COMPRESSION_NONE}, std::uint16_t{COMPRESSION_PACKBITS},
            std::uint16_t{COMPRESSION_ADOBE_DEFLATE}, std::uint16_t{COMPRESSION_LZW}}) {
        TiffLayout layout;
        layout.tiled = tiled;
        layout.big_endian = big_endian;
        layout.compression = compression;
        writeTiff(path("d.tiff"), 37, 23, layout, asBytes(values));
        DepthImage image;
        std::string error;
        ASSERT_TRUE(loadDepthImage(path("d.tiff"), image, error))
            << error << " tiled " << tiled << " big-endian " << big_endian << " compression "
            << compression;
        EXPECT_EQ(image.width, 37U);
        EXPECT_EQ(image.data, values)
            << "tiled " << tiled << " big-endian " << big_endian << " compression " << compression;
      }
    }
  }
}

TEST_F(DepthImages, MissingEmptyAndForeignFiles) {
  depthFails(path("none.png"), "no such file");
  depthFails(dir_.string(), "not a regular file");
  writeBytes(path("empty.png"), "");
  depthFails(path("empty.png"), "empty file");
  writeBytes(path("text.png"), "this is not an image\n");
  depthFails(path("text.png"), "not a PNG or TIFF image");
  writeBytes(path("j.png"), std::string("\xff\xd8\xff\xe0", 4) + std::string(100, 'x'));
  depthFails(path("j.png"), "not a PNG or TIFF image");  // a JPEG
}

TEST_F(DepthImages, WrongKindsOfPng) {
  depthFails(kD435Color, "is colour (RGB); a depth image has one 16-bit channel");
  writePng(path("grey8.png"), 4, 3, 8, PNG_COLOR_TYPE_GRAY, std::vector<std::uint8_t>(12, 9));
  depthFails(path("grey8.png"), "is 8-bit greyscale; a depth image needs 16-bit samples");
  writePng(path("ga.png"), 4, 3, 16, PNG_COLOR_TYPE_GRAY_ALPHA, std::vector<std::uint8_t>(48, 1));
  depthFails(path("ga.png"), "greyscale with alpha");
  writePng(path("rgba.png"), 4, 3, 8, PNG_COLOR_TYPE_RGB_ALPHA, std::vector<std::uint8_t>(48, 1));
  depthFails(path("rgba.png"), "colour with alpha");
}

TEST_F(DepthImages, TruncatedAndCorruptPng) {
  const std::string bytes = fileBytes(kD435Depth);
  ASSERT_GT(bytes.size(), 1000U);
  writeBytes(path("half.png"), bytes.substr(0, bytes.size() / 2));
  depthFails(path("half.png"), "truncated or corrupt PNG");
  writeBytes(path("cut.png"), bytes.substr(0, 20));  // inside IHDR
  depthFails(path("cut.png"), "truncated or corrupt PNG");
  writeBytes(path("noend.png"), bytes.substr(0, bytes.size() - 12));  // IEND missing
  depthFails(path("noend.png"), "truncated or corrupt PNG");
  std::string flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x55);
  writeBytes(path("flipped.png"), flipped);
  depthFails(path("flipped.png"), "truncated or corrupt PNG");
}

TEST_F(DepthImages, AbsurdPngSizesAreRefusedBeforeAllocating) {
  writeDepthPng(path("small.png"), 2, 2, {1, 2, 3, 4});
  const std::string bytes = fileBytes(path("small.png"));
  // IHDR: length (4) "IHDR" (4) width (4) height (4) ... CRC over type and data.
  const auto withSize = [&bytes](std::uint32_t width, std::uint32_t height) {
    std::string edited = bytes;
    putBigEndian(edited, 16, width);
    putBigEndian(edited, 20, height);
    putBigEndian(edited, 29, crc32(edited.substr(12, 17)));
    return edited;
  };
  writeBytes(path("wide.png"), withSize(70000, 1));
  depthFails(path("wide.png"), "70000x1 has a side above 65535 pixels");
  writeBytes(path("huge.png"), withSize(60000, 60000));
  depthFails(path("huge.png"), "more than 2^28 pixels");
  writeBytes(path("claims.png"), withSize(10000, 10000));
  depthFails(path("claims.png"), "claims 10000x10000 pixels, more than its");
}

TEST_F(DepthImages, WrongKindsOfTiff) {
  TiffLayout eight;
  eight.bits = 8;
  writeTiff(path("grey8.tiff"), 5, 4, eight, std::vector<std::uint8_t>(20, 3));
  depthFails(path("grey8.tiff"), "is 8-bit; a depth image needs 16-bit samples");
  depthFails(kPclFloorTiff + "_rgb.tiff", "3 samples per pixel");
}

TEST_F(DepthImages, TruncatedAndAbsurdTiff) {
  // The pcl_floor TIFFs keep their directory at the end: a cut file has none.
  const std::string bytes = fileBytes(kPclFloorTiff + "_depth.tiff");
  writeBytes(path("half.tiff"), bytes.substr(0, bytes.size() / 2));
  depthFails(path("half.tiff"), "truncated or corrupt TIFF");
  writeBytes(path("head.tiff"), bytes.substr(0, 6));
  depthFails(path("head.tiff"), "truncated or corrupt TIFF");
  // Directory first, PackBits strip after it: the cut falls inside the compressed strip.
  const std::vector<std::uint16_t> values = pattern(40, 30);
  const std::string packed = handMadeTiff(40, 30, COMPRESSION_PACKBITS, packBits(values));
  writeBytes(path("packbits.tiff"), packed);
  DepthImage image;
  std::string error;
  ASSERT_TRUE(loadDepthImage(path("packbits.tiff"), image, error)) << error;
  EXPECT_EQ(image.data, values);
  writeBytes(path("cut.tiff"), packed.substr(0, packed.size() - 500));
  depthFails(path("cut.tiff"), "truncated or corrupt TIFF at strip 0");
  // Sizes the file cannot hold are refused before anything is allocated for them: 520 MB
  // uncompressed in a 1 kB file, or 480 MB that PackBits would need 7.5 MB to encode.
  writeBytes(path("claims.tiff"), handMadeTiff(20000, 13000, COMPRESSION_NONE, packed));
  depthFails(path("claims.tiff"), "claims 20000x13000 pixels, more than its");
  writeBytes(path("packed.tiff"), handMadeTiff(60000, 4000, COMPRESSION_PACKBITS, packed));
  depthFails(path("packed.tiff"), "claims 60000x4000 pixels, more than its");
  writeBytes(path("wide.tiff"), handMadeTiff(65536, 1, COMPRESSION_NONE, packed));
  depthFails(path("wide.tiff"), "65536x1 has a side above 65535 pixels");
}

TEST_F(DepthImages, ColorImages) {
  ColorImage image;
  std::string error;
  ASSERT_TRUE(loadColorImage(kD435Color, image, error)) << error;
  EXPECT_EQ(image.width, 640U);
  EXPECT_EQ(image.height, 480U);
  EXPECT_EQ(image.rgb.size(), 640U * 480U * 3U);

  // RGBA: alpha dropped; grey: replicated.
  writePng(path("rgba.png"), 2, 1, 8, PNG_COLOR_TYPE_RGB_ALPHA, {1, 2, 3, 4, 5, 6, 7, 8});
  ASSERT_TRUE(loadColorImage(path("rgba.png"), image, error)) << error;
  EXPECT_EQ(image.rgb, (std::vector<std::uint8_t>{1, 2, 3, 5, 6, 7}));
  writePng(path("grey.png"), 2, 1, 8, PNG_COLOR_TYPE_GRAY, {10, 200});
  ASSERT_TRUE(loadColorImage(path("grey.png"), image, error)) << error;
  EXPECT_EQ(image.rgb, (std::vector<std::uint8_t>{10, 10, 10, 200, 200, 200}));

  // The pcl_floor RGB TIFF, the same size as its depth.
  ASSERT_TRUE(loadColorImage(kPclFloorTiff + "_rgb.tiff", image, error)) << error;
  EXPECT_EQ(image.width, 640U);
  EXPECT_EQ(image.height, 480U);

  colorFails(kD435Depth, "is 16-bit; a colour image has 8-bit samples");
  colorFails(path("none.png"), "no such file");
  const std::string bytes = fileBytes(kD435Color);
  writeBytes(path("half.png"), bytes.substr(0, bytes.size() / 2));
  colorFails(path("half.png"), "truncated or corrupt PNG");
}
