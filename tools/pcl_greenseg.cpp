// pcl_greenseg: GreenSeg ground segmentation of PCD files (one file, or a folder), of depth
// images and of RealSense .bag recordings.

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <functional>
#include <iostream>
#include <mutex>
#include <set>
#include <stdexcept>

#include "depth_source.h"
#include "grid_options.h"
#include "pcl_greenseg/common/process_heap.h"
#include "pcl_greenseg/common/thread_team.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"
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
       "column_scan parameters: the package's YAML with Table 2's three values (0.12 m, "
       "30 deg, 0.5 m; min_distance_to_ego 0.4 m), or the YAML as shipped (0.05 m, 0.4 m, "
       "15 deg, 2.0 m)",
       "table2"},
      {"-obstacles", "F.pcd", "also write the obstacle cloud P_obs^RG (Eq. 21)", ""},
      {"-input_dir", "D", "process every .pcd of a folder (with -output_dir)", ""},
      {"-output_dir", "D", "where batch outputs go: same file names, frame_NNNNNN.pcd for a .bag",
       ""},
      {"-obstacles_dir", "D", "batch: also write <name> obstacle clouds there", ""},
      {"-resume", "",
       "batch: skip frames whose outputs are already complete PCD files, remove the "
       "temporaries of an interrupted run",
       ""},
      {"-threads", "N",
       "-input_dir: segment N frames at once, one pipeline per thread (labels are the same; "
       "frames finish out of order)",
       "1"},
      {"-json", "", "print the summary as one JSON object per frame on stdout", ""},
      {"-grid", "F.yaml",
       "one frame: also write its occupancy grid in base_link (map_server F.yaml + F.pgm, "
       "preview F.png); sequences: pcl_greenseg_costmap",
       ""},
      tools::labelSchemeOption(),
      tools::outputFormatOption(),
  };
  list = tools::join(list, tools::gridOptions(false));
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
  gs::PCDEncoding encoding = gs::PCDEncoding::kBinaryCompressed;
  tools::ExtrinsicsSource extrinsics;
  bool json = false;
  int threads = 1;        ///< -input_dir frames segmented at once
  std::string grid_yaml;  ///< -grid: empty = no grid
  tools::GridSettings grid;
};

gs::GreenSegPipeline makePipeline(const Settings& settings) {
  gs::GreenSegPipeline pipeline(settings.parameters, settings.method);
  if (settings.column_scan) pipeline.setColumnScanParameters(*settings.column_scan);
  return pipeline;
}

/// Serialises the lines of frames segmented at once (-threads).
std::mutex& outputMutex() {
  static std::mutex mutex;
  return mutex;
}

/// What became of one frame. A bad frame is reported and the batch goes on; an output
/// that cannot be written stops it (every later frame would meet the same folder).
enum class Outcome { kWritten, kBadFrame, kNotWritten };

/// -grid: the labelled frame's occupancy grid, as map_server files and a preview.
bool writeGrid(const Settings& settings, const pcl::PointCloud<pcl::PointXYZL>::ConstPtr& labelled,
               std::string& error) {
  auto builder = tools::makeGridBuilder(settings.grid);
  builder.setInputCloud(labelled);
  gs::OccupancyGrid grid;
  if (!builder.compute(grid)) {
    error = settings.grid_yaml + ": cannot build the grid";
    return false;
  }
  return tools::saveGridFiles(settings.grid_yaml, grid, true, error);
}

/// Segments one cloud and writes its outputs; `name` heads the summary line. `result` is
/// reused frame after frame, so a sequence does not reallocate its buffers.
template <typename PointT>
Outcome segmentAndWrite(const Settings& settings, const gs::GreenSegPipeline& pipeline,
                        const pcl::PointCloud<PointT>& cloud, const std::string& name,
                        const std::string& output, const std::string& obstacles,
                        gs::GreenSegResult& result, std::string& error) {
  // A result's first frame: its memory is faulted in before the frame and not in it, so
  // that the frame's -json timings are a frame's (docs/speed.md, "First frames").
  if (result.cloud->points.capacity() == 0)
    gs::prefaultProcessHeap(pipeline.firstFrameHeapBytes(cloud.size()));
  try {
    pipeline.compute(cloud, result);
  } catch (const std::exception& e) {  // a frame the method cannot take: that frame fails
    error = name + ": " + e.what();
    return Outcome::kBadFrame;
  }
  if (!tools::saveCloud(output, result.toGreenSegCloud(settings.scheme), error, settings.encoding))
    return Outcome::kNotWritten;
  if (!obstacles.empty()) {
    auto obstacle_cloud = result.obstacleCloud();
    for (auto& point : obstacle_cloud)
      point.label = gs::encodeLabel(gs::labelFromValue(point.label), settings.scheme);
    if (!tools::saveCloud(obstacles, obstacle_cloud, error, settings.encoding)) {
      std::remove(output.c_str());  // a frame is written whole or not at all
      return Outcome::kNotWritten;
    }
  }
  if (!settings.grid_yaml.empty() && !writeGrid(settings, result.cloud, error)) {
    std::remove(output.c_str());
    if (!obstacles.empty()) std::remove(obstacles.c_str());
    return Outcome::kNotWritten;
  }
  if (!result.search_note.empty()) {
    // Once a run: the slower path is the same choice for every frame of a batch.
    static std::atomic<bool> told{false};
    if (!told.exchange(true))
      std::cerr << "pcl_greenseg: note: " << name << ": no pixel grid, so the voxel path "
                << "(at 640x480 about 0.7x the exact organized path's time; -search kdtree for "
                << "the exact reference, 170-220x slower): " << result.search_note << std::endl;
  }
  const std::string line = settings.json ? result.summaryJson() : name + ": " + result.summary();
  const std::lock_guard<std::mutex> lock(outputMutex());
  std::cout << line << std::endl;
  return Outcome::kWritten;
}

/// One PCD file: load, segment, write. A batch passes the same pipeline and result for
/// every file, so buffers are reused and the times it reports are those of a running node,
/// not of a first frame.
Outcome processFile(const Settings& settings, gs::GreenSegPipeline& pipeline,
                    gs::GreenSegResult& result, const std::string& input, const std::string& output,
                    const std::string& obstacles, std::string& error) {
  tools::Frame frame;
  if (!tools::loadFrame(input, frame, error)) return Outcome::kBadFrame;
  std::optional<gs::Extrinsics> extrinsics;
  if (!settings.extrinsics.lookup(input, extrinsics, error)) return Outcome::kBadFrame;
  tools::setFramePose(pipeline, frame, extrinsics);
  return segmentAndWrite(settings, pipeline, *frame.cloud, tools::baseName(input), output,
                         obstacles, result, error);
}

/// The output folders of a batch and what it did so far.
class Batch {
 public:
  Batch(std::string output_dir, std::optional<std::string> obstacles_dir, bool resume)
      : output_dir_(std::move(output_dir)),
        obstacles_dir_(std::move(obstacles_dir)),
        resume_(resume) {}

  /// Creates the folders; with -resume removes the temporaries an interrupted run left.
  bool prepare(const std::function<bool(const std::string&)>& is_output, std::string& error) {
    if (!tools::ensureFolder(output_dir_, error) ||
        (obstacles_dir_ && !tools::ensureFolder(*obstacles_dir_, error)))
      return false;
    if (obstacles_dir_ && tools::sameFolder(output_dir_, *obstacles_dir_)) {
      error = "-obstacles_dir must differ from -output_dir (the file names are the same)";
      return false;
    }
    if (!resume_) return true;
    std::size_t removed = tools::removeStaleTemporaries(output_dir_, is_output);
    if (obstacles_dir_) removed += tools::removeStaleTemporaries(*obstacles_dir_, is_output);
    if (removed > 0)
      std::cerr << kTool << ": removed " << removed << " temporary files of an interrupted run"
                << std::endl;
    return true;
  }

  std::string output(const std::string& name) const { return tools::joinPath(output_dir_, name); }
  std::string obstacles(const std::string& name) const {
    return obstacles_dir_ ? tools::joinPath(*obstacles_dir_, name) : "";
  }
  /// With -resume: the frame's outputs are all there and complete (then counted skipped).
  bool alreadyDone(const std::string& name) {
    if (!resume_ || !tools::isCompleteOutput(output(name)) ||
        (obstacles_dir_ && !tools::isCompleteOutput(obstacles(name))))
      return false;
    ++skipped_;
    return true;
  }
  /// Counts one frame; false when the batch must stop (an output could not be written).
  bool record(Outcome outcome, const std::string& error) {
    if (outcome == Outcome::kWritten) {
      ++written_;
      return true;
    }
    if (outcome == Outcome::kNotWritten) {
      stop(error);
      return false;
    }
    tools::fail(kTool, error);  // one bad frame is reported; the batch goes on
    ++failed_;
    return true;
  }
  /// The batch cannot go on: an output that cannot be written, an input that cannot be read
  /// further.
  void stop(const std::string& error) { stop_error_ = error; }
  std::size_t handled() const { return written_ + skipped_ + failed_; }

  /// The batch's exit status, with one summary line on stderr ("skipped N already done").
  int finish(std::size_t total) const {
    std::cerr << kTool << ": " << written_ << " frames written, skipped " << skipped_
              << " already done, " << failed_ << " failed" << std::endl;
    if (!stop_error_.empty())
      return tools::fail(kTool, stop_error_ + " (batch stopped after " + std::to_string(handled()) +
                                    (total > 0 ? " of " + std::to_string(total) : "") + " frames)");
    if (tools::interruptSignal() != 0) return tools::interrupted(kTool, handled(), total);
    if (failed_ > 0)
      return tools::fail(
          kTool, std::to_string(failed_) + " of " + std::to_string(handled()) + " frames failed");
    return 0;
  }

 private:
  std::string output_dir_;
  std::optional<std::string> obstacles_dir_;
  bool resume_;
  std::size_t written_ = 0, skipped_ = 0, failed_ = 0;
  std::string stop_error_;
};

/// A bag's output names: frame_NNNNNN.pcd.
bool isFrameName(const std::string& name) {
  return name.size() == 16 && name.rfind("frame_", 0) == 0 && name.compare(12, 4, ".pcd") == 0 &&
         std::all_of(name.begin() + 6, name.begin() + 12,
                     [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; });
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
  if (source.isSequence() ? (!output_dir || !positional.empty())
                          : (output_dir || positional.size() != 1))
    return tools::fail(kTool, source.isSequence() ? "-bag writes into -output_dir D (no file names)"
                                                  : "-depth F writes one output.pcd");
  if (!source.isSequence() && (arguments.has("-resume") || arguments.has("-obstacles_dir")))
    return tools::fail(kTool, "-resume and -obstacles_dir go with -bag or -input_dir");
  if (source.isSequence() && arguments.has("-obstacles"))
    return tools::fail(kTool, "-bag writes obstacle clouds with -obstacles_dir D");

  gs::GreenSegPipeline pipeline = makePipeline(settings);
  if (settings.extrinsics.fixed)
    pipeline.setExtrinsics(settings.extrinsics.fixed->cast<float>());
  else
    std::fprintf(stderr, "%s: no extrinsics: the camera frame is taken as base_link\n", kTool);
  tools::DepthCloud frame;  // the adapter refills the same cloud every frame
  gs::GreenSegResult result;
  if (!source.isSequence()) {
    if (!source.next(frame, error)) return tools::fail(kTool, error);
    if (segmentAndWrite(settings, pipeline, *frame.cloud, frame.name, positional[0],
                        arguments.value("-obstacles").value_or(""), result,
                        error) != Outcome::kWritten)
      return tools::fail(kTool, error);
    return tools::interruptSignal() != 0 ? tools::interrupted(kTool, 1, 1) : 0;
  }

  Batch batch(*output_dir, arguments.value("-obstacles_dir"), arguments.has("-resume"));
  if (!batch.prepare(isFrameName, error)) return tools::fail(kTool, error);
  const std::size_t total = source.frameCount();
  while (tools::interruptSignal() == 0) {
    if (!source.next(frame, error)) {
      if (error.empty()) break;     // the end
      if (!source.canContinue()) {  // damage: every good frame before it is written
        batch.stop(error);
        break;
      }
      batch.record(Outcome::kBadFrame, frame.name + ": " + error);
      continue;
    }
    if (batch.alreadyDone(frame.name)) {
      std::cerr << frame.name << ": already done" << std::endl;
      continue;
    }
    const Outcome outcome =
        segmentAndWrite(settings, pipeline, *frame.cloud, frame.name, batch.output(frame.name),
                        batch.obstacles(frame.name), result, error);
    if (!batch.record(outcome, error)) break;
  }
  if (batch.handled() == 0 && tools::interruptSignal() == 0 && error.empty())
    return tools::fail(kTool, "the input holds no depth frame");
  return batch.finish(total);
}

/// -input_dir D -output_dir D: every .pcd of the folder, in name order.
int processFolder(const Settings& settings, const tools::Arguments& arguments,
                  const std::string& input_dir, const std::string& output_dir) {
  std::string error;
  std::vector<std::string> files;
  if (!tools::listPCDFiles(input_dir, files, error)) return tools::fail(kTool, error);
  if (files.empty()) return tools::fail(kTool, input_dir + ": no .pcd files");
  std::set<std::string> names;
  for (const auto& file : files) names.insert(tools::baseName(file));
  const auto obstacles_dir = arguments.value("-obstacles_dir");
  if (tools::sameFolder(input_dir, output_dir) ||
      (obstacles_dir && tools::sameFolder(input_dir, *obstacles_dir)))
    return tools::fail(kTool,
                       "-output_dir and -obstacles_dir must differ from -input_dir (outputs "
                       "would replace the inputs)");
  Batch batch(output_dir, obstacles_dir, arguments.has("-resume"));
  if (!batch.prepare([&](const std::string& name) { return names.count(name) > 0; }, error))
    return tools::fail(kTool, error);
  // Workers take the next file in name order; each keeps its own pipeline and result, so
  // its buffers are reused frame after frame. One worker is the plain loop.
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stopped{false};
  const auto threads =
      static_cast<std::size_t>(std::min<std::size_t>(settings.threads, files.size()));
  // Built here, where a bad parameter is reported, not inside a thread.
  std::vector<gs::GreenSegPipeline> pipelines(threads, makePipeline(settings));
  std::vector<gs::GreenSegResult> results(threads);
  const auto work = [&](std::size_t worker) {
    gs::GreenSegPipeline& pipeline = pipelines[worker];
    gs::GreenSegResult& result = results[worker];
    std::string frame_error;
    while (!stopped && tools::interruptSignal() == 0) {
      const std::size_t k = next++;
      if (k >= files.size()) break;
      const std::string name = tools::baseName(files[k]);
      const std::string progress =
          "[" + std::to_string(k + 1) + "/" + std::to_string(files.size()) + "] " + name;
      {
        const std::lock_guard<std::mutex> lock(outputMutex());
        if (batch.alreadyDone(name)) {
          std::cerr << progress << ": already done" << std::endl;
          continue;
        }
        std::cerr << progress << std::endl;
      }
      const Outcome outcome = processFile(settings, pipeline, result, files[k], batch.output(name),
                                          batch.obstacles(name), frame_error);
      const std::lock_guard<std::mutex> lock(outputMutex());
      if (!batch.record(outcome, frame_error)) stopped = true;
    }
  };
  // A worker thread that cannot start leaves its share to the others (gs::runThreads).
  gs::runThreads(threads, work);
  return batch.finish(files.size());
}

int run(int argc, char** argv) {
  const auto option_list = options();
  const tools::ToolSpec spec{
      kTool,
      "input.pcd output.pcd [options]\n       " + std::string(kTool) +
          " -input_dir D -output_dir D [options]\n       " + std::string(kTool) +
          " -depth F.png -intrinsics K output.pcd [options]\n       " + std::string(kTool) +
          " -bag F.bag -output_dir D [options]",
      "GreenSeg ground segmentation: labels every point ground (1), obstacle (2),\n"
      "above (3), noise (4) or unknown (0) and writes x y z rgb label rho kappa.",
      option_list,
      tools::kAnyFiles,
      1};
  std::vector<std::string> positional;
  if (const auto status = tools::parseCommandLine(spec, argc, argv, positional)) return *status;
  std::string error;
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
  if (!tools::parseCount(arguments, "-threads", 1, 256, settings.threads, error))
    return tools::fail(kTool, error);
  if (settings.threads > 1 && !arguments.has("-input_dir"))
    return tools::fail(kTool, "-threads goes with -input_dir");
  if (!tools::parseLabelScheme(arguments, settings.scheme, error) ||
      !tools::parseOutputFormat(arguments, settings.encoding, error) ||
      !tools::parseParameterOptions(arguments, settings.parameters, error) ||
      !tools::parseExtrinsicsOptions(arguments, settings.extrinsics, error))
    return tools::fail(kTool, error);
  settings.grid.robot_height = settings.parameters.robot_height;
  if (!tools::parseGridOptions(arguments, settings.grid, error)) return tools::fail(kTool, error);
  if (const auto grid = arguments.value("-grid")) {
    if (arguments.has("-input_dir") || arguments.has("-output_dir"))
      return tools::fail(kTool, "-grid takes one frame; for sequences use pcl_greenseg_costmap");
    if (grid->size() < 6 || grid->compare(grid->size() - 5, 5, ".yaml") != 0)
      return tools::fail(kTool, "-grid '" + *grid + "' must name a .yaml file");
    settings.grid_yaml = *grid;
  }

  tools::installInterruptHandler();
  if (tools::hasDepthInput(arguments)) return processDepth(settings, arguments, positional);

  const auto input_dir = arguments.value("-input_dir");
  const auto output_dir = arguments.value("-output_dir");
  if (input_dir || output_dir) {
    if (!input_dir || !output_dir || !positional.empty())
      return tools::fail(kTool, "batch mode takes -input_dir D -output_dir D and no file names");
    return processFolder(settings, arguments, *input_dir, *output_dir);
  }
  if (arguments.has("-resume") || arguments.has("-obstacles_dir"))
    return tools::fail(kTool, "-resume and -obstacles_dir go with -input_dir or -bag");

  if (positional.size() != 2) return tools::fail(kTool, "need input.pcd output.pcd (see -h)");
  gs::GreenSegPipeline pipeline = makePipeline(settings);
  gs::GreenSegResult result;
  if (processFile(settings, pipeline, result, positional[0], positional[1],
                  arguments.value("-obstacles").value_or(""), error) != Outcome::kWritten)
    return tools::fail(kTool, error);
  return tools::interruptSignal() != 0 ? tools::interrupted(kTool, 1, 1) : 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
