// pcl_greenseg_label_image: an organized labelled cloud as a PNG in the sensor's view,
// one colour per label; several clouds side by side (e.g. Base | GreenSeg).

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include <pcl/PCLImage.h>
#include <pcl/io/png_io.h>
#include <unistd.h>

#include "pcl_greenseg/depth_image_io.h"
#include "pcl_greenseg/evaluation.h"
#include "tool_common.h"

namespace gs = pcl_greenseg;
namespace tools = pcl_greenseg::tools;

namespace {

constexpr const char* kTool = "pcl_greenseg_label_image";
constexpr std::uint32_t kGap = 8;  // pixels between panels

int run(int argc, char** argv) {
  const std::vector<tools::OptionSpec> options = {
      {"-h", "", "print this help", ""},
      {"-field", "name", "the label field to draw", "label"},
      {"-rgb", "F.png", "put this colour image (same size) first, e.g. the camera's view", ""},
      tools::labelSchemeOption(),
  };
  if (argc < 3 || tools::Arguments(argc, argv).has("-h")) {
    tools::printHelp(std::cout, kTool, "labelled.pcd [more.pcd ...] out.png [options]",
                     "Draws organized labelled clouds as label images: ground green, obstacle\n"
                     "purple, above cyan, noise orange, unknown grey.",
                     options);
    return argc < 3 ? 1 : 0;
  }
  std::vector<std::string> positional;
  std::string error;
  if (!tools::checkArguments(argc, argv, options, positional, error))
    return tools::fail(kTool, error);
  const tools::Arguments arguments(argc, argv);
  gs::LabelScheme scheme = gs::LabelScheme::kGreenSeg;
  if (!tools::parseLabelScheme(arguments, scheme, error)) return tools::fail(kTool, error);
  const std::string field = arguments.value("-field").value_or("label");
  if (positional.size() < 2) return tools::fail(kTool, "need labelled.pcd ... out.png");
  const std::string output = positional.back();
  positional.pop_back();

  std::vector<std::vector<std::uint32_t>> panels;
  std::uint32_t width = 0, height = 0;
  for (const auto& path : positional) {
    gs::PCDCloud cloud;
    std::vector<std::uint32_t> labels;
    if (!gs::loadPCD(path, cloud, error) || !gs::readLabelField(cloud.blob, field, labels, error))
      return tools::fail(kTool, error);
    if (cloud.blob.height <= 1) return tools::fail(kTool, path + ": not an organized cloud");
    if (!panels.empty() && (cloud.blob.width != width || cloud.blob.height != height))
      return tools::fail(kTool, path + ": size differs from the first cloud");
    width = cloud.blob.width;
    height = cloud.blob.height;
    panels.push_back(std::move(labels));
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
