// pcl_greenseg_ground_truth: the automatic temporal-consistency ground truth of Sec. 4.4.1,
// from a folder of labelled clouds (file names sorted = time order) and their poses.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include <unistd.h>
#include <nlohmann/json.hpp>

#include "pcl_greenseg/evaluation/evaluation.h"
#include "pcl_greenseg/evaluation/temporal_ground_truth.h"
#include "pcl_greenseg/io/parameters_io.h"
#include "pcl_greenseg/io/tum_trajectory.h"
#include "pose_source.h"
#include "tool_common.h"

namespace gs = pcl_greenseg;
namespace tools = pcl_greenseg::tools;
namespace fs = std::filesystem;

namespace {

constexpr const char* kTool = "pcl_greenseg_ground_truth";
using Truth = gs::TemporalGroundTruth<pcl::PointXYZL>;

const std::vector<tools::OptionSpec> kOwnOptions = {
    {"-h", "", "print this help", ""},
    {"-input_dir", "D", "labelled clouds (x y z label ..., base_link), sorted names = time", ""},
    {"-output_dir", "O", "truth clouds, same names, fields and organization (label 0 = undefined)",
     ""},
    {"-voxel", "m", "edge of the world voxels", "0.05"},
    {"-window", "W", "frames of the window centred on each frame", "10"},
    {"-psi_min", "share", "votes a label needs, share of the denominator, in (0, 1]", "0.9"},
    {"-denominator", "window|observed",
     "psi_min of the window's frames, or of those where the voxel was seen", "window"},
    {"-window_edges", "shift|clip", "near the ends: keep W frames, or cut the window", "shift"},
    {"-all_points", "", "give truth to unlabelled (label 0) points too", ""},
    {"-json", "", "print one JSON object instead of one line per frame", ""},
};
const std::vector<tools::OptionSpec> kOptions = tools::join(kOwnOptions, tools::poseOptions());

bool parsePositive(const tools::Arguments& arguments, const std::string& name, double fallback,
                   double& out, std::string& error) {
  const auto text = arguments.value(name);
  out = fallback;
  if (!text) return true;
  if (!gs::parseNumber(*text, out) || !(out > 0.0)) {
    error = name + " '" + *text + "' is not a positive number";
    return false;
  }
  return true;
}

/// Sets up the class from the options; false with one line on a bad value.
bool configure(const tools::Arguments& arguments, Truth& truth, std::string& error) {
  double voxel = 0.0, window = 0.0, psi_min = 0.0;
  if (!parsePositive(arguments, "-voxel", 0.05, voxel, error) ||
      !parsePositive(arguments, "-window", 10.0, window, error) ||
      !parsePositive(arguments, "-psi_min", 0.9, psi_min, error))
    return false;
  if (window != std::floor(window) || window > 1e6) {
    error = "-window '" + *arguments.value("-window") + "' is not a whole number of frames";
    return false;
  }
  if (psi_min > 1.0) {
    error = "-psi_min '" + *arguments.value("-psi_min") + "' is not in (0, 1]";
    return false;
  }
  const std::string denominator_text = arguments.value("-denominator").value_or("window");
  const auto denominator = gs::psiDenominatorFromString(denominator_text);
  if (!denominator) {
    error = "unknown -denominator " + denominator_text + " (window, observed)";
    return false;
  }
  const std::string edges_text = arguments.value("-window_edges").value_or("shift");
  const auto edges = gs::windowEdgesFromString(edges_text);
  if (!edges) {
    error = "unknown -window_edges " + edges_text + " (shift, clip)";
    return false;
  }
  truth.setVoxelSize(voxel);
  truth.setWindow(static_cast<std::size_t>(window));
  truth.setPsiMin(psi_min);
  truth.setDenominator(*denominator);
  truth.setWindowEdges(*edges);
  truth.setLabelUnlabelledPoints(arguments.has("-all_points"));
  return true;
}

/// One input frame: the file as read (every field kept for the output) and its x y z label.
struct InputFrame {
  gs::PCDCloud pcd;
  pcl::PointCloud<pcl::PointXYZL>::Ptr cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZL>>();
  std::size_t label_offset = 0;
};

bool loadInput(const std::string& path, InputFrame& frame, std::string& error) {
  std::vector<std::uint32_t> labels;
  if (!gs::loadPCD(path, frame.pcd, error) || !gs::toXYZL(frame.pcd.blob, *frame.cloud, error) ||
      !gs::readLabelField(frame.pcd.blob, "label", labels, error)) {
    if (error.find(path) == std::string::npos) error = path + ": " + error;
    return false;
  }
  const auto& fields = frame.pcd.blob.fields;
  const auto label = std::find_if(fields.begin(), fields.end(),
                                  [](const pcl::PCLPointField& f) { return f.name == "label"; });
  // The truth is written back into the same field, as PointXYZL has it.
  if (label->datatype != pcl::PCLPointField::UINT32 || label->count != 1) {
    error = path + ": the label field is not one uint32 (PointXYZL's)";
    return false;
  }
  frame.label_offset = label->offset;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= gs::kNumLabels) {
      error = path + ": point " + std::to_string(i) + " has label " + std::to_string(labels[i]) +
              ", not a greenseg label (0-4)";
      return false;
    }
    (*frame.cloud)[i].label = labels[i];
  }
  return true;
}

/// Writes the truth labels into the frame's own blob: every other field stays as read.
void storeLabels(const pcl::PointCloud<pcl::PointXYZL>& truth, InputFrame& frame) {
  pcl::PCLPointCloud2& blob = frame.pcd.blob;
  for (std::uint32_t row = 0; row < blob.height; ++row) {
    for (std::uint32_t column = 0; column < blob.width; ++column) {
      const std::uint32_t value = truth[std::size_t{row} * blob.width + column].label;
      std::memcpy(&blob.data[std::size_t{row} * blob.row_step +
                             std::size_t{column} * blob.point_step + frame.label_offset],
                  &value, sizeof(value));
    }
  }
}

std::string frameLine(const std::string& name, const gs::TruthCoverage& c) {
  std::ostringstream line;
  line << name << ": window [" << c.window_first << ", " << c.window_last << ") labelled "
       << c.labelled << " defined " << c.defined << " coverage " << std::fixed
       << std::setprecision(4) << c.coverage() << " (ground " << c.truth[1] << ", obstacle "
       << c.truth[2] << ", above " << c.truth[3] << ", noise " << c.truth[4] << ")";
  return line.str();
}

nlohmann::json coverageJson(const gs::TruthCoverage& c) {
  nlohmann::json j;
  j["labelled"] = c.labelled;
  j["defined"] = c.defined;
  const double coverage = c.coverage();
  j["coverage"] = std::isfinite(coverage) ? nlohmann::json(coverage) : nlohmann::json(nullptr);
  for (std::uint32_t label = 1; label < gs::kNumLabels; ++label)
    j["truth"][gs::toString(gs::labelFromValue(label))] = c.truth[label];
  return j;
}

/// A hidden folder inside the output folder, removed with whatever it still holds.
struct StagingFolder {
  explicit StagingFolder(const std::string& output_dir)
      : path(tools::joinPath(output_dir, ".ground_truth_staging_" + std::to_string(::getpid()))) {}
  ~StagingFolder() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  std::string path;
};

bool ensureFolderOnce(const std::string& path, std::string& error) {
  std::error_code code;
  if (!fs::create_directory(path, code)) {
    error = path + ": cannot create the staging folder" + (code ? ": " + code.message() : "");
    return false;
  }
  return true;
}

int run(int argc, char** argv) {
  const tools::ToolSpec spec{
      kTool,
      "-input_dir D -trajectory T -output_dir O [options]",
      "The paper's automatic ground truth (Sec. 4.4.1): world voxels hold each frame's\n"
      "majority label; a voxel's label is the truth of frame t when it holds in at least\n"
      "psi_min of the W frames centred on t, else the truth is 0 (undefined).",
      kOptions,
      tools::kAnyFiles,
      1};
  std::vector<std::string> positional;
  if (const auto status = tools::parseCommandLine(spec, argc, argv, positional)) return *status;
  std::string error;
  if (!positional.empty()) return tools::fail(kTool, "unexpected argument " + positional.front());
  const tools::Arguments arguments(argc, argv);
  const auto input_dir = arguments.value("-input_dir");
  const auto output_dir = arguments.value("-output_dir");
  if (!input_dir || !output_dir) return tools::fail(kTool, "need -input_dir and -output_dir");
  Truth truth;
  if (!configure(arguments, truth, error)) return tools::fail(kTool, error);

  std::vector<std::string> files;
  if (!tools::listPCDFiles(*input_dir, files, error)) return tools::fail(kTool, error);
  if (files.empty()) return tools::fail(kTool, *input_dir + ": no .pcd files");
  std::vector<gs::TumPose> tum;
  std::string trajectory;
  if (!tools::loadBasePoses(arguments, tum, trajectory, error)) return tools::fail(kTool, error);
  std::vector<Eigen::Isometry3d> poses(tum.size());
  for (std::size_t k = 0; k < tum.size(); ++k) poses[k] = tum[k].pose;
  if (poses.size() != files.size())
    return tools::fail(kTool, *input_dir + " has " + std::to_string(files.size()) + " clouds but " +
                                  trajectory + " has " + std::to_string(poses.size()) + " poses");
  if (!tools::ensureFolder(*output_dir, error)) return tools::fail(kTool, error);
  std::error_code code;
  if (fs::equivalent(*input_dir, *output_dir, code))
    return tools::fail(kTool, "-output_dir is -input_dir: refusing to overwrite the input");

  // Truths are written into a staging folder and moved in only when every frame succeeded:
  // a bad frame late in the sequence leaves no partial set of truth files.
  const StagingFolder staging(*output_dir);
  if (!ensureFolderOnce(staging.path, error)) return tools::fail(kTool, error);

  // Streamed: a frame is read once, when the first window needing it comes up, and kept
  // only until its own truth is written.
  truth.setSequenceLength(files.size());
  std::map<std::size_t, InputFrame> loaded;
  std::size_t added = 0;
  gs::TruthCoverage total;
  nlohmann::json frames = nlohmann::json::array();
  const bool json = arguments.has("-json");
  for (std::size_t t = 0; t < files.size(); ++t) {
    for (const std::size_t last = truth.windowOf(t, files.size()).second; added < last; ++added) {
      InputFrame& frame = loaded[added];
      if (!loadInput(files[added], frame, error)) return tools::fail(kTool, error);
      if (!truth.addFrame(*frame.cloud, poses[added]))
        return tools::fail(kTool, files[added] +
                                      ": a point or the pose is not usable (not finite, "
                                      "or beyond 2^20 voxels)");
    }
    InputFrame& frame = loaded.at(t);
    truth.setInputCloud(frame.cloud);
    pcl::PointCloud<pcl::PointXYZL> output;
    if (!truth.compute(t, output)) return tools::fail(kTool, files[t] + ": no truth computed");
    storeLabels(output, frame);
    const std::string name = tools::baseName(files[t]);
    if (!gs::savePCDAtomic(tools::joinPath(staging.path, name), frame.pcd.blob,
                           frame.pcd.sensor_origin, frame.pcd.sensor_orientation, error))
      return tools::fail(kTool, error);
    loaded.erase(t);
    const gs::TruthCoverage& c = truth.getCoverage();
    total.labelled += c.labelled;
    total.defined += c.defined;
    for (std::uint32_t label = 0; label < gs::kNumLabels; ++label)
      total.truth[label] += c.truth[label];
    if (json) {
      nlohmann::json j = coverageJson(c);
      j["name"] = name;
      j["window"] = {c.window_first, c.window_last};
      frames.push_back(j);
    } else {
      std::cout << frameLine(name, c) << '\n';
    }
  }
  for (const std::string& file : files) {
    const std::string name = tools::baseName(file);
    fs::rename(tools::joinPath(staging.path, name), tools::joinPath(*output_dir, name), code);
    if (code)
      return tools::fail(kTool, *output_dir + "/" + name + ": cannot write: " + code.message());
  }
  if (json) {
    nlohmann::json j = coverageJson(total);
    j["frames"] = frames;
    j["voxel"] = truth.getVoxelSize();
    j["window"] = truth.getWindow();
    j["psi_min"] = truth.getPsiMin();
    j["denominator"] = gs::toString(truth.getDenominator());
    j["window_edges"] = gs::toString(truth.getWindowEdges());
    std::cout << j.dump() << '\n';
  } else {
    total.window_first = 0;
    total.window_last = files.size();
    std::cout << frameLine("total (" + std::to_string(files.size()) + " frames)", total) << '\n';
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
