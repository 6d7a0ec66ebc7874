// pcl_greenseg_label_image: an organized labelled cloud as a PNG in the sensor's view,
// one colour per label; several clouds side by side (e.g. Base | GreenSeg). -top_view draws
// the same labels from above instead (a bird's-eye view of base_link).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include <pcl/PCLImage.h>
#include <pcl/conversions.h>
#include <pcl/io/png_io.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include "pcl_greenseg/evaluation/evaluation.h"
#include "pcl_greenseg/io/depth_image_io.h"
#include "tool_common.h"

namespace gs = pcl_greenseg;
namespace tools = pcl_greenseg::tools;

namespace {

constexpr const char* kTool = "pcl_greenseg_label_image";
constexpr std::uint32_t kGap = 8;  // pixels between panels

/// The ground rectangle of a top view: x (forward) up the image, y (left) to the left.
struct TopView {
  double x0 = 0.0, x1 = 4.0, y0 = -2.0, y1 = 2.0, resolution = 0.02;
  std::uint32_t width() const {
    return static_cast<std::uint32_t>(std::lround((y1 - y0) / resolution));
  }
  std::uint32_t height() const {
    return static_cast<std::uint32_t>(std::lround((x1 - x0) / resolution));
  }
};

bool parseTopView(const std::string& text, TopView& view, std::string& error) {
  double v[5];
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &v[4],
                  &tail) != 5 ||
      !(v[1] > v[0]) || !(v[3] > v[2]) || !(v[4] > 0.0) || (v[1] - v[0]) / v[4] > 8192.0 ||
      (v[3] - v[2]) / v[4] > 8192.0) {
    error = "-top_view '" + text +
            "' is not x0,x1,y0,y1,metres_per_pixel (x1 > x0, y1 > y0, at "
            "most 8192 pixels a side)";
    return false;
  }
  view = {v[0], v[1], v[2], v[3], v[4]};
  return true;
}

/// Per top-view pixel, the index of the highest point that falls in it (-1: none), so an
/// overhang hides what lies under it, as seen from above.
std::vector<std::int64_t> topViewIndex(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                       const TopView& view) {
  const std::uint32_t w = view.width(), h = view.height();
  std::vector<std::int64_t> index(static_cast<std::size_t>(w) * h, -1);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const double col = (view.y1 - p.y) / view.resolution, row = (view.x1 - p.x) / view.resolution;
    if (col < 0.0 || row < 0.0 || col >= w || row >= h) continue;
    auto& slot = index[static_cast<std::size_t>(row) * w + static_cast<std::size_t>(col)];
    if (slot < 0 || cloud[static_cast<std::size_t>(slot)].z < p.z)
      slot = static_cast<std::int64_t>(i);
  }
  return index;
}

int run(int argc, char** argv) {
  const std::vector<tools::OptionSpec> options = {
      {"-h", "", "print this help", ""},
      {"-field", "name", "the label field to draw", "label"},
      {"-rgb", "F.png", "put this colour image (same size) first, e.g. the camera's view", ""},
      {"-top_view", "x0,x1,y0,y1,m",
       "draw from above instead: the first cloud's x y z (base_link, x up the image) at m "
       "metres per pixel, every panel's labels on those points (same point order)",
       ""},
      tools::labelSchemeOption(),
  };
  const tools::ToolSpec spec{
      kTool,
      "labelled.pcd [more.pcd ...] out.png [options]",
      "Draws organized labelled clouds as label images: ground green, obstacle\n"
      "purple, above cyan, noise orange, unknown grey.",
      options,
      tools::kAnyFiles,
      2};
  std::vector<std::string> positional;
  if (const auto status = tools::parseCommandLine(spec, argc, argv, positional)) return *status;
  std::string error;
  const tools::Arguments arguments(argc, argv);
  gs::LabelScheme scheme = gs::LabelScheme::kGreenSeg;
  if (!tools::parseLabelScheme(arguments, scheme, error)) return tools::fail(kTool, error);
  const std::string field = arguments.value("-field").value_or("label");
  if (positional.size() < 2) return tools::fail(kTool, "need labelled.pcd ... out.png");
  const std::string output = positional.back();
  positional.pop_back();

  std::optional<TopView> top_view;
  if (const auto text = arguments.value("-top_view")) {
    top_view.emplace();
    if (!parseTopView(*text, *top_view, error)) return tools::fail(kTool, error);
  }
  std::vector<std::vector<std::uint32_t>> panels;
  std::uint32_t width = 0, height = 0;
  pcl::PointCloud<pcl::PointXYZ> first_points;
  for (const auto& path : positional) {
    gs::PCDCloud cloud;
    std::vector<std::uint32_t> labels;
    if (!gs::loadPCD(path, cloud, error) || !gs::readLabelField(cloud.blob, field, labels, error))
      return tools::fail(kTool, error);
    if (cloud.blob.height <= 1 && !top_view)
      return tools::fail(kTool, path + ": not an organized cloud");
    if (!panels.empty() && (cloud.blob.width != width || cloud.blob.height != height))
      return tools::fail(kTool, path + ": size differs from the first cloud");
    width = cloud.blob.width;
    height = cloud.blob.height;
    if (top_view && panels.empty()) tools::fromBlob(cloud.blob, first_points);
    panels.push_back(std::move(labels));
  }
  if (top_view) {
    // Each panel becomes a top view: pixel -> the highest point above it -> that point's label.
    const std::vector<std::int64_t> index = topViewIndex(first_points, *top_view);
    for (auto& labels : panels) {
      std::vector<std::uint32_t> drawn(index.size(), 0);
      for (std::size_t k = 0; k < index.size(); ++k)
        if (index[k] >= 0) drawn[k] = labels[static_cast<std::size_t>(index[k])];
      labels = std::move(drawn);
    }
    width = top_view->width();
    height = top_view->height();
    if (arguments.has("-rgb")) return tools::fail(kTool, "-rgb goes with the sensor's view only");
  }

  std::optional<gs::ColorImage> color;
  if (const auto rgb = arguments.value("-rgb")) {
    gs::ColorImage loaded;
    if (!gs::loadColorImage(*rgb, loaded, error)) return tools::fail(kTool, error);
    if (loaded.width != width || loaded.height != height)
      return tools::fail(kTool, *rgb + ": size differs from the clouds");
    color = std::move(loaded);
  }
  const std::size_t count = panels.size() + (color ? 1 : 0);

  pcl::PCLImage image;
  image.encoding = "rgb8";
  image.height = height;
  image.width = static_cast<std::uint32_t>(count) * (width + kGap) - kGap;
  image.step = image.width * 3;
  image.data.assign(static_cast<std::size_t>(image.step) * image.height, 255);
  const auto pixel = [&](std::size_t panel, std::uint32_t u, std::uint32_t v) {
    return &image.data[v * image.step + (panel * (width + kGap) + u) * 3];
  };
  if (color) {
    for (std::uint32_t v = 0; v < height; ++v)
      for (std::uint32_t u = 0; u < width; ++u)
        std::copy_n(&color->rgb[(static_cast<std::size_t>(v) * width + u) * 3], 3, pixel(0, u, v));
  }
  const std::size_t first = color ? 1 : 0;
  for (std::size_t k = 0; k < panels.size(); ++k)
    for (std::uint32_t v = 0; v < height; ++v)
      for (std::uint32_t u = 0; u < width; ++u) {
        const auto c = gs::labelColor(gs::decodeLabel(panels[k][v * width + u], scheme));
        auto* p = pixel(first + k, u, v);
        p[0] = c.r;
        p[1] = c.g;
        p[2] = c.b;
      }

  // savePNGFile reports nothing: write beside the target, check, then rename.
  const std::string temporary = output + ".tmp." + std::to_string(::getpid()) + ".png";
  pcl::io::savePNGFile(temporary, image);
  std::error_code code;
  if (std::filesystem::file_size(temporary, code) == 0 || code) {
    std::filesystem::remove(temporary, code);
    return tools::fail(kTool, output + ": cannot write the PNG file");
  }
  std::filesystem::rename(temporary, output, code);
  if (code) {
    std::filesystem::remove(temporary, code);
    return tools::fail(kTool, output + ": " + code.message());
  }
  std::printf("%s: %u x %u, %zu panel(s)\n", output.c_str(), image.width, image.height, count);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
