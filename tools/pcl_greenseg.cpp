// pcl_greenseg: GreenSeg ground segmentation of PCD files (one file, or a folder), of depth
// images and of RealSense .bag recordings.

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "depth_source.h"
#include "pcl_greenseg/greenseg_pipeline.h"
#include "tool_common.h"

namespace gs = pcl_greenseg;
namespace tools = pcl_greenseg::tools;

namespace {

constexpr const char* kTool = "pcl_greenseg";

std::vector<tools::OptionSpec> options() {
  std::vector<tools::OptionSpec> list = {
      {"-h", "", "print this help", ""},
      {"-method", "name",
       "greenseg (the full pipeline), base (Eqs. 1-8 alone), column_scan (the paper's "
       "baseline), sac_plane or organized_multiplane (PCL's plane segmentations)",
       "greenseg"},
      {"-column_scan_defaults", "table2|shipped",
       "column_scan parameters: the paper's Table 2 values, or the package's own YAML "
       "(0.05 m, 0.4 m, 15 deg, 2.0 m)",
       "table2"},
      {"-obstacles", "F.pcd", "also write the obstacle cloud P_obs^RG (Eq. 21)", ""},
      {"-input_dir", "D", "process every .pcd of a folder (with -output_dir)", ""},
      {"-output_dir", "D", "where batch outputs go: same file names, frame_NNNNNN.pcd for a .bag",
       ""},
      {"-obstacles_dir", "D", "batch: also write <name> obstacle clouds there", ""},
      {"-json", "", "print the summary as one JSON object per frame on stdout", ""},
      tools::labelSchemeOption(),
  };
  // -rgb only matters to pcl_greenseg_depth2pcd: labelled clouds carry the label colours.
  for (const auto& option : tools::depthInputOptions())
    if (option.name != "-rgb") list.push_back(option);
  list = tools::join(list, tools::extrinsicsOptions());
  return tools::join(list, tools::parameterOptions());
}

struct Settings {
  gs::GreenSegParameters parameters;
  gs::Method method = gs::Method::kGreenSeg;
  std::optional<gs::ColumnScanParameters> column_scan;  ///< unset: Table 2 (fromTable2)
  gs::LabelScheme scheme = gs::LabelScheme::kGreenSeg;
  tools::ExtrinsicsSource extrinsics;
  bool json = false;
};

gs::GreenSegPipeline makePipeline(const Settings& settings) {
  gs::GreenSegPipeline pipeline(settings.parameters, settings.method);
  if (settings.column_scan) pipeline.setColumnScanParameters(*settings.column_scan);
  return pipeline;
}

/// Segments one cloud and writes its outputs; `name` heads the summary line. `result` is
/// reused frame after frame, so a sequence does not reallocate its buffers.
template <typename PointT>
bool segmentAndWrite(const Settings& settings, const gs::GreenSegPipeline& pipeline,
                     const pcl::PointCloud<PointT>& cloud, const std::string& name,
                     const std::string& output, const std::string& obstacles,
                     gs::GreenSegResult& result, std::string& error) {
  try {
    pipeline.compute(cloud, result);
  } catch (const std::runtime_error& e) {  // a frame the method cannot take: that frame fails
    error = name + ": " + e.what();
    return false;
  }
  if (!tools::saveCloud(output, result.toGreenSegCloud(settings.scheme), error)) return false;
  if (!obstacles.empty()) {
    auto obstacle_cloud = result.obstacleCloud();
    for (auto& point : obstacle_cloud)
      point.label = gs::encodeLabel(gs::labelFromValue(point.label), settings.scheme);
    if (!tools::saveCloud(obstacles, obstacle_cloud, error)) {
      std::remove(output.c_str());  // a frame is written whole or not at all
      return false;
    }
  }
  if (settings.json) {
    std::cout << result.summaryJson() << std::endl;
  } else {
    std::cout << name << ": " << result.summary() << std::endl;
  }
  return true;
}

/// One PCD file: load, segment, write. Returns false with a one-line error. A batch passes
/// the same pipeline and result for every file, so buffers are reused and the times it
/// reports are those of a running node, not of a first frame.
bool processFile(const Settings& settings, gs::GreenSegPipeline& pipeline,
                 gs::GreenSegResult& result, const std::string& input, const std::string& output,
                 const std::string& obstacles, std::string& error) {
  tools::Frame frame;
  if (!tools::loadFrame(input, frame, error)) return false;
  std::optional<gs::Extrinsics> extrinsics;
  if (!settings.extrinsics.lookup(input, extrinsics, error)) return false;
  tools::setFramePose(pipeline, frame, extrinsics);
  return segmentAndWrite(settings, pipeline, *frame.cloud, tools::baseName(input), output,
                         obstacles, result, error);
}

/// A depth image or a recording: every frame through the pipeline in the optical frame.
int processDepth(const Settings& settings, const tools::Arguments& arguments,
                 const std::vector<std::string>& positional) {
  std::string error;
  if (settings.extrinsics.use_table)
    return tools::fail(kTool, "-extrinsics_table goes with .pcd files");
  tools::DepthSource source;
  if (!source.open(arguments, error)) return tools::fail(kTool, error);
  const auto output_dir = arguments.value("-output_dir");
  const auto obstacles_dir = arguments.value("-obstacles_dir");
  if (source.isSequence() ? (!output_dir || !positional.empty())
                          : (output_dir || positional.size() != 1))
    return tools::fail(kTool, source.isSequence() ? "-bag writes into -output_dir D (no file names)"
                                                  : "-depth F writes one output.pcd");
  if ((output_dir && !tools::ensureFolder(*output_dir, error)) ||
      (obstacles_dir && !tools::ensureFolder(*obstacles_dir, error)))
    return tools::fail(kTool, error);

  gs::GreenSegPipeline pipeline = makePipeline(settings);
  if (settings.extrinsics.fixed)
    pipeline.setExtrinsics(settings.extrinsics.fixed->cast<float>());
  else
    std::fprintf(stderr, "%s: no extrinsics: the camera frame is taken as base_link\n", kTool);
  tools::DepthCloud frame;  // the adapter refills the same cloud every frame
  gs::GreenSegResult result;
  std::size_t frames = 0;
  while (source.next(frame, error)) {
    const std::string output =
        output_dir ? tools::joinPath(*output_dir, frame.name) : positional[0];
    const std::string obstacles = obstacles_dir ? tools::joinPath(*obstacles_dir, frame.name)
                                                : arguments.value("-obstacles").value_or("");
    if (!segmentAndWrite(settings, pipeline, *frame.cloud, frame.name, output, obstacles, result,
                         error))
      return tools::fail(kTool, error);
    ++frames;
  }
  if (!error.empty()) return tools::fail(kTool, error);  // after the frames before the damage
  if (frames == 0) return tools::fail(kTool, "the input holds no depth frame");
  return 0;
}

int run(int argc, char** argv) {
  const auto option_list = options();
  if (argc < 2 || tools::Arguments(argc, argv).has("-h")) {
    tools::printHelp(std::cout, kTool,
                     "input.pcd output.pcd [options]\n       " + std::string(kTool) +
                         " -input_dir D -output_dir D [options]\n       " + std::string(kTool) +
                         " -depth F.png -intrinsics K output.pcd [options]\n       " +
                         std::string(kTool) + " -bag F.bag -output_dir D [options]",
                     "GreenSeg ground segmentation: labels every point ground (1), obstacle (2),\n"
                     "above (3), noise (4) or unknown (0) and writes x y z rgb label rho kappa.",
                     option_list);
    return argc < 2 ? 1 : 0;
  }
  std::vector<std::string> positional;
  std::string error;
  if (!tools::checkArguments(argc, argv, option_list, positional, error))
    return tools::fail(kTool, error);
  const tools::Arguments arguments(argc, argv);

  Settings settings;
  if (const auto method = arguments.value("-method"))
    if (!gs::fromString(*method, settings.method))
      return tools::fail(kTool, "-method '" + *method + "' is not one of " + gs::methodNames());
  if (const auto defaults = arguments.value("-column_scan_defaults")) {
    if (*defaults == "shipped")
      settings.column_scan = gs::ColumnScanParameters::shipped();
    else if (*defaults != "table2")
      return tools::fail(kTool,
                         "-column_scan_defaults '" + *defaults + "' is not one of table2, shipped");
  }
  settings.json = arguments.has("-json");
  if (!tools::parseLabelScheme(arguments, settings.scheme, error) ||
      !tools::parseParameterOptions(arguments, settings.parameters, error) ||
      !tools::parseExtrinsicsOptions(arguments, settings.extrinsics, error))
    return tools::fail(kTool, error);

  if (tools::hasDepthInput(arguments)) return processDepth(settings, arguments, positional);

  const auto input_dir = arguments.value("-input_dir");
  const auto output_dir = arguments.value("-output_dir");
  if (input_dir || output_dir) {
    if (!input_dir || !output_dir || !positional.empty())
      return tools::fail(kTool, "batch mode takes -input_dir D -output_dir D and no file names");
    std::vector<std::string> files;
    if (!tools::listPCDFiles(*input_dir, files, error)) return tools::fail(kTool, error);
    if (files.empty()) return tools::fail(kTool, *input_dir + ": no .pcd files");
    const auto obstacles_dir = arguments.value("-obstacles_dir");
    if (!tools::ensureFolder(*output_dir, error) ||
        (obstacles_dir && !tools::ensureFolder(*obstacles_dir, error)))
      return tools::fail(kTool, error);
    std::size_t failed = 0;
    gs::GreenSegPipeline pipeline = makePipeline(settings);
    gs::GreenSegResult result;
    for (std::size_t k = 0; k < files.size(); ++k) {
      const std::string name = tools::baseName(files[k]);
      std::cerr << "[" << (k + 1) << "/" << files.size() << "] " << name << std::endl;
      const std::string obstacles = obstacles_dir ? tools::joinPath(*obstacles_dir, name) : "";
      if (!processFile(settings, pipeline, result, files[k], tools::joinPath(*output_dir, name),
                       obstacles, error)) {
        tools::fail(kTool, error);  // one bad frame is reported; the batch goes on
        ++failed;
      }
    }
    if (failed > 0)
      return tools::fail(
          kTool, std::to_string(failed) + " of " + std::to_string(files.size()) + " frames failed");
    return 0;
  }

  if (positional.size() != 2) return tools::fail(kTool, "need input.pcd output.pcd (see -h)");
  gs::GreenSegPipeline pipeline = makePipeline(settings);
  gs::GreenSegResult result;
  if (!processFile(settings, pipeline, result, positional[0], positional[1],
                   arguments.value("-obstacles").value_or(""), error))
    return tools::fail(kTool, error);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
