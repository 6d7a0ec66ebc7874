#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pcl_greenseg {

/// A 16-bit depth image, row-major, native byte order: data[v * width + u] is pixel (u, v).
/// The unit is the sensor's (CameraIntrinsics::depth_scale metres each); 0 = no depth.
struct DepthImage {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<std::uint16_t> data;
};

/// An 8-bit colour image, row-major, 3 bytes (r, g, b) per pixel.
struct ColorImage {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<std::uint8_t> rgb;
};

/// Reads a 16-bit single-channel depth image: PNG (greyscale, 16 bits, any interlacing) or
/// TIFF (16-bit unsigned, one sample per pixel, strips or tiles, any codec libtiff has),
/// recognised by the file signature. Refused with one line in `error` naming the file: a
/// missing or unreadable file, anything else than PNG or TIFF, 8-bit, colour, alpha or
/// palette images, truncated or corrupt data, and sizes no depth sensor has (a side above
/// 65535, more than 2^28 pixels, or more pixels than the file's bytes can encode). On failure
/// `image` is left unchanged.
bool loadDepthImage(const std::string& path, DepthImage& image, std::string& error);

/// Reads an 8-bit colour image as RGB: PNG (RGB, RGBA, greyscale with or without alpha,
/// palette; alpha is dropped, grey replicated) or TIFF (any photometric libtiff can convert
/// to RGBA). 16-bit PNGs are refused: they are depth images given as colour. Same size
/// bounds and error conventions as loadDepthImage.
bool loadColorImage(const std::string& path, ColorImage& image, std::string& error);

}  // namespace pcl_greenseg
