// pcl_greenseg_depth2pcd: depth images or RealSense .bag recordings to organized PCD files.

#include <cstdio>
#include <iostream>

#include <pcl/common/io.h>

#include "depth_source.h"
#include "tool_common.h"

namespace gs = pcl_greenseg;
namespace tools = pcl_greenseg::tools;

namespace {

constexpr const char* kTool = "pcl_greenseg_depth2pcd";

bool write(const std::string& path, const tools::DepthCloud& frame, gs::PCDEncoding encoding,
           std::string& error) {
  if (frame.has_color) return tools::saveCloud(path, *frame.cloud, error, encoding);
  pcl::PointCloud<pcl::PointXYZ> xyz;  // no colour given: no rgb field to mislead a viewer
  pcl::copyPointCloud(*frame.cloud, xyz);
  return tools::saveCloud(path, xyz, error, encoding);
}

int run(int argc, char** argv) {
  std::vector<tools::OptionSpec> options = {
      {"-h", "", "print this help", ""},
      {"-output_dir", "D", "with -bag: one frame_NNNNNN.pcd per depth frame, in frame order", ""},
      tools::outputFormatOption(),
  };
  options = tools::join(options, tools::depthInputOptions());
  options = tools::join(options, tools::extrinsicsOptions());
  const tools::ToolSpec spec{
      kTool,
      "-depth F.png -intrinsics K output.pcd [options]\n       " + std::string(kTool) +
          " -bag F.bag -output_dir D [options]",
      "Deprojects 16-bit depth (librealsense's model) into organized clouds: in the\n"
      "camera's optical frame, or in base_link with an extrinsics option (Eq. 1).",
      options,
      tools::kAnyFiles,
      1};
  std::vector<std::string> positional;
  if (const auto status = tools::parseCommandLine(spec, argc, argv, positional)) return *status;
  std::string error;
  const tools::Arguments arguments(argc, argv);
  tools::ExtrinsicsSource extrinsics;
  gs::PCDEncoding encoding = gs::PCDEncoding::kBinaryCompressed;
  if (!tools::parseExtrinsicsOptions(arguments, extrinsics, error) ||
      !tools::parseOutputFormat(arguments, encoding, error))
    return tools::fail(kTool, error);
  if (extrinsics.use_table) return tools::fail(kTool, "-extrinsics_table goes with .pcd files");

  tools::DepthSource source;
  if (!source.open(arguments, error)) return tools::fail(kTool, error);
  if (extrinsics.fixed) source.setExtrinsics(extrinsics.fixed->cast<float>());
  const auto output_dir = arguments.value("-output_dir");
  if (source.isSequence() ? (!output_dir || !positional.empty())
                          : (output_dir || positional.size() != 1))
    return tools::fail(kTool, source.isSequence() ? "-bag writes into -output_dir D (no file names)"
                                                  : "-depth F writes one output.pcd");
  if (output_dir && !tools::ensureFolder(*output_dir, error)) return tools::fail(kTool, error);

  tools::DepthCloud frame;
  std::size_t frames = 0;
  while (source.next(frame, error)) {
    const std::string output =
        output_dir ? tools::joinPath(*output_dir, frame.name) : positional[0];
    if (!write(output, frame, encoding, error)) return tools::fail(kTool, error);
    std::printf("%s: %ux%u, %s\n", output.c_str(), frame.cloud->width, frame.cloud->height,
                extrinsics.fixed ? "base_link" : "optical frame");
    ++frames;
  }
  if (!error.empty()) return tools::fail(kTool, error);
  if (frames == 0) return tools::fail(kTool, "the input holds no depth frame");
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
