#include "pcl_greenseg/mapping/map_server_io.h"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <system_error>
#include <vector>

#include <pcl/io/png_io.h>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/io/parameters_io.h"
#include "pcl_greenseg/io/pcd_io.h"

namespace pcl_greenseg {

namespace {

constexpr unsigned char kPgmOccupied = 0;
constexpr unsigned char kPgmFree = 254;
constexpr unsigned char kPgmUnknown = 205;

std::string shortest(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return {buffer, result.ptr};
}

bool fail(std::string& error, const std::string& path, const std::string& what) {
  error = path + ": " + what;
  return false;
}

/// Next whitespace-separated token of a PGM header, skipping '#' comments to end of line.
bool pgmToken(const std::string& bytes, std::size_t& at, std::string& token) {
  token.clear();
  while (at < bytes.size()) {
    const char c = bytes[at];
    if (c == '#') {
      while (at < bytes.size() && bytes[at] != '\n') ++at;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++at;
    } else {
      break;
    }
  }
  while (at < bytes.size() && !std::isspace(static_cast<unsigned char>(bytes[at])))
    token += bytes[at++];
  return !token.empty();
}

bool pgmNumber(const std::string& bytes, std::size_t& at, std::uint64_t& value) {
  std::string token;
  if (!pgmToken(bytes, at, token) || token.size() > 10) return false;
  const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
  return result.ec == std::errc() && result.ptr == token.data() + token.size();
}

struct Thresholds {
  double occupied = 0.65;
  double free = 0.196;
  bool negate = false;
};

bool loadPgm(const std::string& path, const Thresholds& thresholds, OccupancyGrid& grid,
             std::string& error) {
  std::string bytes;
  if (!readTextFile(path, bytes, error)) return false;
  std::size_t at = 0;
  std::string magic;
  std::uint64_t width = 0;
  std::uint64_t height = 0;
  std::uint64_t maxval = 0;
  if (!pgmToken(bytes, at, magic) || magic != "P5")
    return fail(error, path, "not a binary PGM (P5) image");
  if (!pgmNumber(bytes, at, width) || !pgmNumber(bytes, at, height) ||
      !pgmNumber(bytes, at, maxval))
    return fail(error, path, "malformed PGM header");
  if (maxval != 255) return fail(error, path, "only 8-bit PGM (maxval 255) is supported");
  if (width == 0 || height == 0 || static_cast<double>(width) * height > kMaxGridCells)
    return fail(error, path,
                "image size " + std::to_string(width) + " x " + std::to_string(height) +
                    " is not a usable grid");
  ++at;  // the single whitespace byte before the raster
  if (bytes.size() < at || bytes.size() - at != width * height)
    return fail(error, path,
                "raster holds " + std::to_string(bytes.size() - std::min(at, bytes.size())) +
                    " bytes, the header says " + std::to_string(width * height));
  grid.width = static_cast<std::uint32_t>(width);
  grid.height = static_cast<std::uint32_t>(height);
  grid.data.assign(width * height, kCellUnknown);
  for (std::uint64_t image_row = 0; image_row < height; ++image_row)
    for (std::uint64_t col = 0; col < width; ++col) {
      const double shade = static_cast<unsigned char>(bytes[at + image_row * width + col]) / 255.0;
      const double occupancy = thresholds.negate ? shade : 1.0 - shade;
      std::int8_t& cell = grid.data[(height - 1 - image_row) * width + col];
      if (occupancy > thresholds.occupied)
        cell = kCellOccupied;
      else if (occupancy < thresholds.free)
        cell = kCellFree;
    }
  return true;
}

bool hasSuffix(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::string formatMapServerYaml(const OccupancyGrid& grid, const std::string& image_name) {
  return "image: " + image_name + "\nmode: trinary\nresolution: " + shortest(grid.resolution) +
         "\norigin: [" + shortest(grid.origin_x) + ", " + shortest(grid.origin_y) +
         ", 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

std::string formatMapServerPgm(const OccupancyGrid& grid) {
  std::string out = "P5\n# CREATOR: pcl_greenseg " + shortest(grid.resolution) + " m/pix\n" +
                    std::to_string(grid.width) + " " + std::to_string(grid.height) + "\n255\n";
  const std::size_t header = out.size();
  out.resize(header + grid.data.size());
  for (std::uint32_t row = 0; row < grid.height; ++row)
    for (std::uint32_t col = 0; col < grid.width; ++col) {
      const std::int8_t cell = grid.at(col, row);
      const unsigned char shade = cell == kCellOccupied ? kPgmOccupied
                                  : cell == kCellFree   ? kPgmFree
                                                        : kPgmUnknown;
      out[header + static_cast<std::size_t>(grid.height - 1 - row) * grid.width + col] =
          static_cast<char>(shade);
    }
  return out;
}

bool saveMapServer(const std::string& yaml_path, const OccupancyGrid& grid, std::string& error) {
  if (!hasSuffix(yaml_path, ".yaml"))
    return fail(error, yaml_path, "the map file must end in .yaml");
  if (grid.data.size() != static_cast<std::size_t>(grid.width) * grid.height || grid.data.empty())
    return fail(error, yaml_path, "the grid is empty or its size disagrees with width x height");
  const std::string pgm_path = yaml_path.substr(0, yaml_path.size() - 5) + ".pgm";
  const std::string image_name = std::filesystem::path(pgm_path).filename().string();
  // The image first: a YAML on disk always names a complete image.
  return writeTextFileAtomic(pgm_path, formatMapServerPgm(grid), error) &&
         writeTextFileAtomic(yaml_path, formatMapServerYaml(grid, image_name), error);
}

bool loadMapServer(const std::string& yaml_path, OccupancyGrid& grid, std::string& error) {
  std::string text;
  if (!readTextFile(yaml_path, text, error)) return false;
  std::vector<YamlEntry> entries;
  if (!parseFlatYaml(text, entries, error)) return fail(error, yaml_path, error);
  OccupancyGrid loaded;
  Thresholds thresholds;
  std::string image;
  std::vector<double> numbers;
  bool seen_resolution = false, seen_origin = false, seen_occupied = false, seen_free = false;
  for (const YamlEntry& entry : entries) {
    const std::string& key = entry.key;
    const std::string scalar = entry.values.size() == 1 ? entry.values[0] : std::string();
    if (key == "image") {
      image = scalar;
    } else if (key == "mode") {
      if (scalar != "trinary")
        return fail(error, yaml_path,
                    "mode '" + printable(scalar) + "' is not supported (trinary only)");
    } else if (key == "origin") {
      if (!yamlNumbers(entry, 3, numbers, error)) return fail(error, yaml_path, error);
      if (numbers[2] != 0.0)
        return fail(error, yaml_path, "a rotated origin (yaw != 0) is not supported");
      loaded.origin_x = numbers[0];
      loaded.origin_y = numbers[1];
      seen_origin = true;
    } else if (key == "resolution" || key == "occupied_thresh" || key == "free_thresh" ||
               key == "negate") {
      if (!yamlNumbers(entry, 0, numbers, error)) return fail(error, yaml_path, error);
      const double value = numbers[0];
      if (key == "resolution") {
        loaded.resolution = value;
        seen_resolution = true;
      } else if (key == "occupied_thresh") {
        thresholds.occupied = value;
        seen_occupied = true;
      } else if (key == "free_thresh") {
        thresholds.free = value;
        seen_free = true;
      } else {
        thresholds.negate = value != 0.0;
      }
    }
  }
  if (image.empty() || !seen_resolution || !seen_origin || !seen_occupied || !seen_free)
    return fail(error, yaml_path,
                "needs image, resolution, origin, occupied_thresh and free_thresh");
  if (!(loaded.resolution > 0.0)) return fail(error, yaml_path, "resolution must be > 0");
  if (!(thresholds.free >= 0.0 && thresholds.free <= thresholds.occupied &&
        thresholds.occupied <= 1.0))
    return fail(error, yaml_path,
                "thresholds must satisfy 0 <= free_thresh <= occupied_thresh <= 1");
  std::filesystem::path image_path(image);
  if (image_path.is_relative())
    image_path = std::filesystem::path(yaml_path).parent_path() / image_path;
  if (!loadPgm(image_path.string(), thresholds, loaded, error)) return false;
  grid = std::move(loaded);
  return true;
}

bool saveGridPreviewPng(const std::string& png_path, const OccupancyGrid& grid,
                        std::string& error) {
  if (grid.data.empty()) return fail(error, png_path, "the grid is empty");
  std::vector<unsigned char> rgb(grid.data.size() * 3);
  const LabelColor occupied = labelColor(Label::kObstacle);
  const LabelColor free = labelColor(Label::kGround);
  const LabelColor unknown{128, 128, 128};
  for (std::uint32_t row = 0; row < grid.height; ++row)
    for (std::uint32_t col = 0; col < grid.width; ++col) {
      const std::int8_t cell = grid.at(col, row);
      const LabelColor& c = cell == kCellOccupied ? occupied : cell == kCellFree ? free : unknown;
      unsigned char* p =
          &rgb[(static_cast<std::size_t>(grid.height - 1 - row) * grid.width + col) * 3];
      p[0] = c.r;
      p[1] = c.g;
      p[2] = c.b;
    }
  // saveRgbPNGFile reports nothing: write beside the target, check, then rename.
  const std::string temporary = png_path + ".tmp." + std::to_string(::getpid()) + ".png";
  pcl::io::saveRgbPNGFile(temporary, rgb.data(), static_cast<int>(grid.width),
                          static_cast<int>(grid.height));
  std::error_code code;
  if (std::filesystem::file_size(temporary, code) == 0 || code) {
    std::filesystem::remove(temporary, code);
    return fail(error, png_path, "cannot write the PNG file");
  }
  std::filesystem::rename(temporary, png_path, code);
  if (code) {
    std::filesystem::remove(temporary, code);
    return fail(error, png_path, code.message());
  }
  return true;
}

}  // namespace pcl_greenseg
