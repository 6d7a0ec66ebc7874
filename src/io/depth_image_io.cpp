#include "pcl_greenseg/io/depth_image_io.h"

#include <png.h>
#include <tiffio.h>

#include <algorithm>
#include <csetjmp>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <utility>

namespace pcl_greenseg {

namespace {

constexpr std::uint32_t kMaxSide = 65535;
constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 28;
/// Deflate cannot compress beyond about 1032:1, PackBits 64:1. A header that claims more
/// pixels than the file's bytes could encode at that ratio is corrupt, and is refused before
/// any allocation sized by it.
constexpr std::uint64_t kMaxCompressionRatio = 1100;

enum class Format { kPng, kTiff };

bool fail(std::string& error, const std::string& path, const std::string& message) {
  error = path + ": " + message;
  return false;
}

/// A readable regular file in one of the two formats, by its signature.
bool probe(const std::string& path, Format& format, std::uint64_t& file_size, std::string& error) {
  std::error_code code;
  const auto status = std::filesystem::status(path, code);
  if (code || !std::filesystem::exists(status)) return fail(error, path, "no such file");
  if (!std::filesystem::is_regular_file(status)) return fail(error, path, "not a regular file");
  file_size = std::filesystem::file_size(path, code);
  if (code) return fail(error, path, "cannot read the file size");
  if (file_size == 0) return fail(error, path, "empty file");
  std::ifstream file(path, std::ios::binary);
  unsigned char signature[8] = {};
  if (!file.read(reinterpret_cast<char*>(signature), sizeof(signature)).good() &&
      file.gcount() <= 0)
    return fail(error, path, "cannot read");
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  const auto starts = [&signature](const char* bytes) {
    return std::memcmp(signature, bytes, 4) == 0;
  };
  if (std::memcmp(signature, kPng, sizeof(kPng)) == 0) {
    format = Format::kPng;
    // The TIFF and BigTIFF magics hold NUL bytes; starts() compares exactly 4 of them.
    // NOLINTNEXTLINE(bugprone-string-literal-with-embedded-nul)
  } else if (starts("II*\0") || starts("MM\0*") || starts("II+\0") || starts("MM\0+")) {
    format = Format::kTiff;
  } else {
    return fail(error, path, "not a PNG or TIFF image (unrecognised signature)");
  }
  return true;
}

/// The bounds every reader applies to the header's size before allocating from it.
bool checkSize(std::uint64_t width, std::uint64_t height, std::uint64_t encoded_bytes,
               std::uint64_t file_size, std::uint64_t max_ratio, std::string& message) {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width == 0 || height == 0) {
    message = "has no pixels (" + size + ")";
  } else if (width > kMaxSide || height > kMaxSide) {
    message = size + " has a side above " + std::to_string(kMaxSide) + " pixels";
  } else if (width * height > kMaxPixels) {
    message = size + " has more than 2^28 pixels";
  } else if (encoded_bytes > file_size * max_ratio) {
    message = "claims " + size + " pixels, more than its " + std::to_string(file_size) +
              " bytes can hold (truncated or corrupt)";
  } else {
    return true;
  }
  return false;
}

bool hostIsLittleEndian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// ---- PNG ------------------------------------------------------------------------------

/// libpng reports errors by calling pngError, which must not return: it records the message
/// and longjmps back into pngGuarded. Only libpng calls run between the two, so the jump
/// skips no C++ destructor.
struct PngContext {
  std::jmp_buf jump;
  std::string message;
};

void pngError(png_structp png, png_const_charp message) {
  auto* context = static_cast<PngContext*>(png_get_error_ptr(png));
  context->message = message != nullptr ? message : "libpng error";
  std::longjmp(context->jump, 1);
}

/// Warnings (unknown chunks, bad gamma...) change no pixel; libpng would print them to stderr.
void pngWarning(png_structp, png_const_charp) {}

template <typename Body>
bool pngGuarded(PngContext& context, Body&& body) {
  if (setjmp(context.jump) != 0) return false;
  body();
  return true;
}

struct PngHeader {
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, color_type = 0, interlace = 0;
};

/// Owns the FILE and libpng's structs.
class PngFile {
 public:
  PngFile() = default;
  PngFile(const PngFile&) = delete;
  PngFile& operator=(const PngFile&) = delete;
  ~PngFile() {
    if (png_ != nullptr)
      png_destroy_read_struct(&png_, info_ != nullptr ? &info_ : nullptr, nullptr);
    if (file_ != nullptr) std::fclose(file_);
  }

  bool open(const std::string& path, PngHeader& header, std::string& message) {
    file_ = std::fopen(path.c_str(), "rb");
    if (file_ == nullptr) {
      message = "cannot open";
      return false;
    }
    png_ = png_create_read_struct(PNG_LIBPNG_VER_STRING, &context_, pngError, pngWarning);
    if (png_ != nullptr) info_ = png_create_info_struct(png_);
    if (png_ == nullptr || info_ == nullptr) {
      message = "libpng could not start";
      return false;
    }
    png_structp png = png_;
    png_infop info = info_;
    FILE* file = file_;
    return guarded(
        [png, info, file, &header] {
          png_init_io(png, file);
          png_read_info(png, info);
          png_get_IHDR(png, info, &header.width, &header.height, &header.bit_depth,
                       &header.color_type, &header.interlace, nullptr, nullptr);
        },
        message);
  }

  template <typename Body>
  bool guarded(Body&& body, std::string& message) {
    if (pngGuarded(context_, std::forward<Body>(body))) return true;
    message = "truncated or corrupt PNG (" + context_.message + ")";
    return false;
  }

  /// After the transforms: rows of exactly `row_bytes` each, read into `pixels`.
  bool readRows(std::uint8_t* pixels, std::size_t row_bytes, png_uint_32 height,
                std::string& message) {
    png_structp png = png_;
    png_infop info = info_;
    std::size_t actual_row_bytes = 0;
    if (!guarded(
            [png, info, &actual_row_bytes] {
              png_set_interlace_handling(png);
              png_read_update_info(png, info);
              actual_row_bytes = png_get_rowbytes(png, info);
            },
            message))
      return false;
    if (actual_row_bytes != row_bytes) {
      message = "unsupported PNG layout (" + std::to_string(actual_row_bytes) +
                " bytes per row, expected " + std::to_string(row_bytes) + ")";
      return false;
    }
    std::vector<png_bytep> rows(height);
    for (png_uint_32 v = 0; v < height; ++v) rows[v] = pixels + v * row_bytes;
    png_bytepp row_pointers = rows.data();
    // png_read_end checks the rest of the file (CRCs, IEND): a cut-off file is refused.
    return guarded(
        [png, row_pointers] {
          png_read_image(png, row_pointers);
          png_read_end(png, nullptr);
        },
        message);
  }

  png_structp png() const { return png_; }

 private:
  FILE* file_ = nullptr;
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
  PngContext context_;
};

std::string pngKind(const PngHeader& header) {
  switch (header.color_type) {
    case PNG_COLOR_TYPE_GRAY:
      return std::to_string(header.bit_depth) + "-bit greyscale";
    case PNG_COLOR_TYPE_GRAY_ALPHA:
      return "greyscale with alpha";
    case PNG_COLOR_TYPE_PALETTE:
      return "a palette image";
    case PNG_COLOR_TYPE_RGB:
      return "colour (RGB)";
    case PNG_COLOR_TYPE_RGB_ALPHA:
      return "colour with alpha (RGBA)";
    default:
      return "colour type " + std::to_string(header.color_type);
  }
}

std::uint64_t pngChannels(const PngHeader& header) {
  switch (header.color_type) {
    case PNG_COLOR_TYPE_GRAY_ALPHA:
      return 2;
    case PNG_COLOR_TYPE_RGB:
      return 3;
    case PNG_COLOR_TYPE_RGB_ALPHA:
      return 4;
    default:
      return 1;  // grey, palette indices
  }
}

std::uint64_t pngEncodedBytes(const PngHeader& header, std::uint64_t channels) {
  // Each row is a filter byte plus its packed samples.
  const std::uint64_t row_bits = std::uint64_t{header.width} * channels * header.bit_depth;
  return std::uint64_t{header.height} * (1 + (row_bits + 7) / 8);
}

bool loadDepthPng(const std::string& path, std::uint64_t file_size, DepthImage& image,
                  std::string& message) {
  PngFile file;
  PngHeader header;
  if (!file.open(path, header, message)) return false;
  if (header.color_type != PNG_COLOR_TYPE_GRAY) {
    message = "is " + pngKind(header) + "; a depth image has one 16-bit channel";
    return false;
  }
  if (header.bit_depth != 16) {
    message = "is " + std::to_string(header.bit_depth) +
              "-bit greyscale; a depth image needs 16-bit samples";
    return false;
  }
  if (!checkSize(header.width, header.height, pngEncodedBytes(header, 1), file_size,
                 kMaxCompressionRatio, message))
    return false;
  DepthImage out;
  out.width = header.width;
  out.height = header.height;
  out.data.resize(std::size_t{out.width} * out.height);
  // PNG stores samples big-endian; have libpng deliver native ones.
  png_structp png = file.png();
  if (hostIsLittleEndian() && !file.guarded([png] { png_set_swap(png); }, message)) return false;
  if (!file.readRows(reinterpret_cast<std::uint8_t*>(out.data.data()),
                     std::size_t{out.width} * sizeof(std::uint16_t), out.height, message))
    return false;
  image = std::move(out);
  return true;
}

bool loadColorPng(const std::string& path, std::uint64_t file_size, ColorImage& image,
                  std::string& message) {
  PngFile file;
  PngHeader header;
  if (!file.open(path, header, message)) return false;
  if (header.bit_depth > 8) {
    message = "is " + std::to_string(header.bit_depth) +
              "-bit; a colour image has 8-bit samples (is this the depth image?)";
    return false;
  }
  if (!checkSize(header.width, header.height, pngEncodedBytes(header, pngChannels(header)),
                 file_size, kMaxCompressionRatio, message))
    return false;
  png_structp png = file.png();
  const int color_type = header.color_type;
  const int bit_depth = header.bit_depth;
  // Everything becomes 8-bit RGB: palettes expanded, grey replicated, alpha (also a tRNS
  // chunk's, which expansion turns into alpha) dropped.
  if (!file.guarded(
          [png, color_type, bit_depth] {
            if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
            if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8)
              png_set_expand_gray_1_2_4_to_8(png);
            if ((color_type & PNG_COLOR_MASK_COLOR) == 0) png_set_gray_to_rgb(png);
            png_set_strip_alpha(png);
          },
          message))
    return false;
  ColorImage out;
  out.width = header.width;
  out.height = header.height;
  out.rgb.resize(std::size_t{out.width} * out.height * 3);
  if (!file.readRows(out.rgb.data(), std::size_t{out.width} * 3, out.height, message)) return false;
  image = std::move(out);
  return true;
}

// ---- TIFF -----------------------------------------------------------------------------

/// libtiff's per-handle handlers (libtiff >= 4.5): the first error becomes our message;
/// returning 1 keeps libtiff's global handler from printing to stderr.
int tiffError(TIFF*, void* user_data, const char* module, const char* format, va_list args) {
  auto* message = static_cast<std::string*>(user_data);
  if (!message->empty()) return 1;
  char text[512];
  std::vsnprintf(text, sizeof(text), format, args);
  *message = (module != nullptr ? std::string(module) + ": " : std::string()) + text;
  return 1;
}

int tiffWarning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

class TiffFile {
 public:
  TiffFile() = default;
  TiffFile(const TiffFile&) = delete;
  TiffFile& operator=(const TiffFile&) = delete;
  ~TiffFile() {
    if (tiff_ != nullptr) TIFFClose(tiff_);
  }

  bool open(const std::string& path, std::string& message) {
    TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
    if (options == nullptr) {
      message = "libtiff could not start";
      return false;
    }
    TIFFOpenOptionsSetErrorHandlerExtR(options, tiffError, &libtiff_message_);
    TIFFOpenOptionsSetWarningHandlerExtR(options, tiffWarning, nullptr);
    TIFFOpenOptionsSetMaxSingleMemAlloc(options, static_cast<tmsize_t>(kMaxPixels * 4));
    // "m": read(), not mmap(): a file truncated while mapped would raise SIGBUS.
    tiff_ = TIFFOpenExt(path.c_str(), "rm", options);
    TIFFOpenOptionsFree(options);
    if (tiff_ == nullptr) {
      message = "truncated or corrupt TIFF (" + libtiffMessage() + ")";
      return false;
    }
    return true;
  }

  std::string libtiffMessage() const {
    return libtiff_message_.empty() ? "libtiff gave no reason" : libtiff_message_;
  }

  TIFF* get() const { return tiff_; }

 private:
  TIFF* tiff_ = nullptr;
  std::string libtiff_message_;
};

struct TiffHeader {
  std::uint32_t width = 0, height = 0;
  std::uint16_t bits = 0, samples = 0, format = 0, photometric = 0, compression = 0;
};

bool readTiffHeader(TIFF* tiff, TiffHeader& header, std::string& message) {
  if (TIFFGetField(tiff, TIFFTAG_IMAGEWIDTH, &header.width) != 1 ||
      TIFFGetField(tiff, TIFFTAG_IMAGELENGTH, &header.height) != 1) {
    message = "corrupt TIFF (no image size)";
    return false;
  }
  TIFFGetFieldDefaulted(tiff, TIFFTAG_BITSPERSAMPLE, &header.bits);
  TIFFGetFieldDefaulted(tiff, TIFFTAG_SAMPLESPERPIXEL, &header.samples);
  TIFFGetFieldDefaulted(tiff, TIFFTAG_SAMPLEFORMAT, &header.format);
  TIFFGetFieldDefaulted(tiff, TIFFTAG_COMPRESSION, &header.compression);
  if (TIFFGetField(tiff, TIFFTAG_PHOTOMETRIC, &header.photometric) != 1)
    header.photometric = PHOTOMETRIC_MINISBLACK;
  return true;
}

std::uint64_t tiffMaxRatio(const TiffHeader& header) {
  return header.compression == COMPRESSION_NONE ? 1 : kMaxCompressionRatio;
}

/// Copies the 16-bit samples of every strip or tile into `pixels` (width x height).
bool readTiffSamples(TiffFile& file, const TiffHeader& header, std::uint16_t* pixels,
                     std::string& message) {
  TIFF* tiff = file.get();
  const std::size_t width = header.width;
  if (TIFFIsTiled(tiff) != 0) {
    std::uint32_t tile_width = 0, tile_height = 0;
    TIFFGetField(tiff, TIFFTAG_TILEWIDTH, &tile_width);
    TIFFGetField(tiff, TIFFTAG_TILELENGTH, &tile_height);
    const tmsize_t tile_bytes = TIFFTileSize(tiff);
    if (tile_width == 0 || tile_height == 0 ||
        static_cast<std::uint64_t>(tile_bytes) !=
            std::uint64_t{tile_width} * tile_height * sizeof(std::uint16_t)) {
      message = "corrupt TIFF (tile size)";
      return false;
    }
    std::vector<std::uint16_t> tile(std::size_t{tile_width} * tile_height);
    for (std::uint32_t y = 0; y < header.height; y += tile_height) {
      for (std::uint32_t x = 0; x < header.width; x += tile_width) {
        const std::uint32_t index = TIFFComputeTile(tiff, x, y, 0, 0);
        if (TIFFReadEncodedTile(tiff, index, tile.data(), tile_bytes) != tile_bytes) {
          message = "truncated or corrupt TIFF at tile " + std::to_string(index) + " (" +
                    file.libtiffMessage() + ")";
          return false;
        }
        const std::uint32_t rows = std::min(tile_height, header.height - y);
        const std::uint32_t columns = std::min(tile_width, header.width - x);
        for (std::uint32_t r = 0; r < rows; ++r) {
          std::copy_n(tile.data() + std::size_t{r} * tile_width, columns,
                      pixels + (std::size_t{y} + r) * width + x);
        }
      }
    }
    return true;
  }
  std::uint32_t rows_per_strip = 0;
  TIFFGetFieldDefaulted(tiff, TIFFTAG_ROWSPERSTRIP, &rows_per_strip);
  rows_per_strip = std::clamp<std::uint32_t>(rows_per_strip, 1, header.height);
  const std::uint32_t strips = (header.height + rows_per_strip - 1) / rows_per_strip;
  if (TIFFNumberOfStrips(tiff) < strips) {
    message = "corrupt TIFF (" + std::to_string(TIFFNumberOfStrips(tiff)) + " strips for " +
              std::to_string(header.height) + " rows)";
    return false;
  }
  for (std::uint32_t strip = 0; strip < strips; ++strip) {
    const std::uint32_t first_row = strip * rows_per_strip;
    const std::uint32_t rows = std::min(rows_per_strip, header.height - first_row);
    const tmsize_t bytes = static_cast<tmsize_t>(std::size_t{rows} * width * sizeof(std::uint16_t));
    if (TIFFReadEncodedStrip(tiff, strip, pixels + std::size_t{first_row} * width, bytes) !=
        bytes) {
      message = "truncated or corrupt TIFF at strip " + std::to_string(strip) + " (" +
                file.libtiffMessage() + ")";
      return false;
    }
  }
  return true;
}

bool loadDepthTiff(const std::string& path, std::uint64_t file_size, DepthImage& image,
                   std::string& message) {
  TiffFile file;
  TiffHeader header;
  if (!file.open(path, message) || !readTiffHeader(file.get(), header, message)) return false;
  if (header.samples != 1) {
    message = "has " + std::to_string(header.samples) +
              " samples per pixel (colour or alpha); a depth image has one";
    return false;
  }
  if (header.photometric == PHOTOMETRIC_PALETTE) {
    message = "is a palette image; a depth image has one 16-bit channel";
    return false;
  }
  if (header.bits != 16) {
    message = "is " + std::to_string(header.bits) + "-bit; a depth image needs 16-bit samples";
    return false;
  }
  if (header.format != SAMPLEFORMAT_UINT) {
    message = "has signed or floating-point samples; a depth image holds unsigned integers";
    return false;
  }
  if (header.photometric != PHOTOMETRIC_MINISBLACK) {
    message = "has photometric interpretation " + std::to_string(header.photometric) +
              "; a depth image is MinIsBlack";
    return false;
  }
  const std::uint64_t encoded = std::uint64_t{header.width} * header.height * 2;
  if (!checkSize(header.width, header.height, encoded, file_size, tiffMaxRatio(header), message))
    return false;
  DepthImage out;
  out.width = header.width;
  out.height = header.height;
  out.data.resize(std::size_t{out.width} * out.height);
  // libtiff swaps 16-bit samples of the other byte order itself.
  if (!readTiffSamples(file, header, out.data.data(), message)) return false;
  image = std::move(out);
  return true;
}

bool loadColorTiff(const std::string& path, std::uint64_t file_size, ColorImage& image,
                   std::string& message) {
  TiffFile file;
  TiffHeader header;
  if (!file.open(path, message) || !readTiffHeader(file.get(), header, message)) return false;
  const std::uint64_t encoded = std::uint64_t{header.width} * header.height *
                                std::max<std::uint16_t>(header.samples, 1) *
                                std::max<std::uint16_t>(header.bits, 1) / 8;
  if (!checkSize(header.width, header.height, encoded, file_size, tiffMaxRatio(header), message))
    return false;
  char reason[1024] = "";
  if (TIFFRGBAImageOK(file.get(), reason) != 1) {
    message = std::string("unsupported colour TIFF (") + reason + ")";
    return false;
  }
  std::vector<std::uint32_t> raster(std::size_t{header.width} * header.height);
  if (TIFFReadRGBAImageOriented(file.get(), header.width, header.height, raster.data(),
                                ORIENTATION_TOPLEFT, 1) != 1) {
    message = "truncated or corrupt TIFF (" + file.libtiffMessage() + ")";
    return false;
  }
  ColorImage out;
  out.width = header.width;
  out.height = header.height;
  out.rgb.resize(raster.size() * 3);
  for (std::size_t i = 0; i < raster.size(); ++i) {
    out.rgb[3 * i] = static_cast<std::uint8_t>(TIFFGetR(raster[i]));
    out.rgb[3 * i + 1] = static_cast<std::uint8_t>(TIFFGetG(raster[i]));
    out.rgb[3 * i + 2] = static_cast<std::uint8_t>(TIFFGetB(raster[i]));
  }
  image = std::move(out);
  return true;
}

/// The shared front of both loaders: probe the file, pick the reader, prefix the file name.
template <typename Image>
bool loadImage(const std::string& path, Image& image, std::string& error, const char* what,
               bool (*png)(const std::string&, std::uint64_t, Image&, std::string&),
               bool (*tiff)(const std::string&, std::uint64_t, Image&, std::string&)) {
  try {
    Format format = Format::kPng;
    std::uint64_t file_size = 0;
    if (!probe(path, format, file_size, error)) return false;
    std::string message;
    const bool ok = (format == Format::kPng ? png : tiff)(path, file_size, image, message);
    return ok || fail(error, path, message);
  } catch (const std::exception& e) {
    return fail(error, path, std::string("cannot read the ") + what + " image: " + e.what());
  }
}

}  // namespace

bool loadDepthImage(const std::string& path, DepthImage& image, std::string& error) {
  return loadImage(path, image, error, "depth", loadDepthPng, loadDepthTiff);
}

bool loadColorImage(const std::string& path, ColorImage& image, std::string& error) {
  return loadImage(path, image, error, "colour", loadColorPng, loadColorTiff);
}

}  // namespace pcl_greenseg
