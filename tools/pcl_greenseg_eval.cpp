// Scores predicted labels against truth labels (Eqs. 22-25), for one pair of clouds or
// micro-averaged over two folders of same-name clouds.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>

#include "pcl_greenseg/evaluation.h"
#include "pcl_greenseg/evaluation_report.h"
#include "pcl_greenseg/pcd_io.h"
#include "tool_common.h"

namespace fs = std::filesystem;
namespace pg = pcl_greenseg;
using pcl_greenseg::tools::OptionSpec;

namespace tools = pcl_greenseg::tools;

namespace {

constexpr const char* kTool = "pcl_greenseg_eval";

const std::vector<OptionSpec> kOptions = {
    {"-h", "", "print this help", ""},
    {"-truth_map", "name", "truth labels to classes: greenseg, reference, groundfloor or mosd",
     "greenseg"},
    {"-label_scheme", "name", "predicted numbering: greenseg, reference or groundfloor",
     "greenseg"},
    {"-truth_field", "name", "label field of the truth cloud", "label"},
    {"-pred_field", "name", "label field of the predicted cloud", "label"},
    {"-pred_dir", "dir", "evaluate every .pcd in dir (sorted) against -truth_dir", ""},
    {"-truth_dir", "dir", "truth clouds, same file names as in -pred_dir", ""},
    {"-csv", "file", "write per-frame scores and the micro-averaged \"all\" block", ""},
    {"-json", "", "print one JSON object instead of the table", ""},
};

constexpr const char* kDescription =
    "Per-class precision, recall, F1 and IoU over {ground, obstacle, above, noise}, their\n"
    "mean over the classes present in the truth, the confusion matrix and the share of\n"
    "obstacle points predicted ground, and the overall label agreement (evaluated points\n"
    "predicted in their truth class). Truth points the truth map leaves out are ignored.\n"
    "Two labellings of one frame compare the same way: pcl_greenseg_eval a.pcd b.pcd gives\n"
    "their agreement on b's labelled points and the IoU of their ground.\n"
    "With -pred_dir/-truth_dir the frames' confusion matrices are summed (micro-average);\n"
    "a frame that fails is reported on stderr and left out, and the exit status is 1.";

struct Options {
  pg::TruthMap truth_map;
  pg::LabelScheme scheme = pg::LabelScheme::kGreenSeg;
  std::string truth_field = "label";
  std::string pred_field = "label";
};

struct FramePaths {
  std::string name;
  std::string predicted;
  std::string truth;
};

bool evaluateFrame(const FramePaths& frame, const Options& options, pg::ConfusionMatrix& matrix,
                   std::string& error) {
  pg::PCDCloud predicted, truth;
  if (!pg::loadPCD(frame.predicted, predicted, error) || !pg::loadPCD(frame.truth, truth, error))
    return false;
  std::string why;
  if (!pg::evaluateClouds(truth.blob, options.truth_field, options.truth_map, predicted.blob,
                          options.pred_field, options.scheme, matrix, why)) {
    error = frame.predicted + " vs " + frame.truth + ": " + why;
    return false;
  }
  return true;
}

// Every .pcd of pred_dir, sorted by name, paired with the same name in truth_dir; a
// missing truth file is a per-frame error rather than a reason to skip silently.
bool listFrames(const std::string& pred_dir, const std::string& truth_dir,
                std::vector<FramePaths>& frames, std::vector<std::string>& frame_errors,
                std::string& error) {
  std::error_code ec;
  if (!fs::is_directory(pred_dir, ec)) {
    error = "-pred_dir " + pred_dir + " is no directory";
    return false;
  }
  if (!fs::is_directory(truth_dir, ec)) {
    error = "-truth_dir " + truth_dir + " is no directory";
    return false;
  }
  std::vector<std::string> names;
  for (fs::directory_iterator it(pred_dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".pcd" && it->is_regular_file(ec))
      names.push_back(it->path().filename().string());
  if (ec) {
    error = "cannot list " + pred_dir + ": " + ec.message();
    return false;
  }
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    const fs::path truth = fs::path(truth_dir) / name;
    if (!fs::exists(truth, ec)) {
      frame_errors.push_back("frame " + name + ": no truth file " + truth.string());
      continue;
    }
    frames.push_back({name, (fs::path(pred_dir) / name).string(), truth.string()});
  }
  return true;
}

int run(int argc, char** argv) {
  if (pcl::console::find_switch(argc, argv, "-h") ||
      pcl::console::find_switch(argc, argv, "--help")) {
    pcl_greenseg::tools::printHelp(std::cout, kTool, "predicted.pcd truth.pcd [options]",
                                   kDescription, kOptions);
    return 0;
  }
  std::vector<std::string> positional;
  std::string error;
  if (!pcl_greenseg::tools::checkArguments(argc, argv, kOptions, positional, error))
    return pcl_greenseg::tools::fail(kTool, error);

  Options options;
  std::string truth_map = "greenseg", scheme = "greenseg", pred_dir, truth_dir, csv;
  pcl::console::parse_argument(argc, argv, "-truth_map", truth_map);
  pcl::console::parse_argument(argc, argv, "-label_scheme", scheme);
  pcl::console::parse_argument(argc, argv, "-truth_field", options.truth_field);
  pcl::console::parse_argument(argc, argv, "-pred_field", options.pred_field);
  pcl::console::parse_argument(argc, argv, "-pred_dir", pred_dir);
  pcl::console::parse_argument(argc, argv, "-truth_dir", truth_dir);
  pcl::console::parse_argument(argc, argv, "-csv", csv);
  const bool json = pcl::console::find_switch(argc, argv, "-json");

  const auto map = pg::truthMapFromString(truth_map);
  if (!map)
    return pcl_greenseg::tools::fail(
        kTool, "unknown -truth_map " + truth_map + " (greenseg, reference, groundfloor, mosd)");
  options.truth_map = *map;
  const auto label_scheme = pg::labelSchemeFromString(scheme);
  if (!label_scheme)
    return pcl_greenseg::tools::fail(
        kTool, "unknown -label_scheme " + scheme + " (greenseg, reference, groundfloor)");
  options.scheme = *label_scheme;

  std::vector<FramePaths> frames;
  std::vector<std::string> frame_errors;
  const bool folders = !pred_dir.empty() || !truth_dir.empty();
  if (folders) {
    if (pred_dir.empty() || truth_dir.empty())
      return pcl_greenseg::tools::fail(kTool, "-pred_dir and -truth_dir go together");
    if (!positional.empty())
      return pcl_greenseg::tools::fail(kTool, "give either two files or -pred_dir/-truth_dir");
    if (!listFrames(pred_dir, truth_dir, frames, frame_errors, error))
      return pcl_greenseg::tools::fail(kTool, error);
  } else {
    if (positional.size() != 2)
      return pcl_greenseg::tools::fail(kTool, "need predicted.pcd truth.pcd (see -h)");
    frames.push_back({fs::path(positional[0]).filename().string(), positional[0], positional[1]});
  }

  // PCL's reader logs its own complaints; loadPCD already reports one line per failure.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  std::vector<pg::FrameEvaluation> results;
  pg::ConfusionMatrix total;
  for (const FramePaths& frame : frames) {
    pg::ConfusionMatrix matrix;
    if (!evaluateFrame(frame, options, matrix, error)) {
      frame_errors.push_back(folders ? "frame " + frame.name + ": " + error : error);
      continue;
    }
    total += matrix;
    results.push_back({frame.name, matrix});
  }
  for (const std::string& e : frame_errors) pcl_greenseg::tools::fail(kTool, e);
  if (results.empty())
    return frame_errors.empty() ? pcl_greenseg::tools::fail(kTool, "no .pcd in " + pred_dir) : 1;

  if (!csv.empty() && !pg::writeTextFileAtomic(csv, pg::formatCsv(results, total), error))
    return pcl_greenseg::tools::fail(kTool, error);
  if (json)
    std::cout << pg::formatJson(total, results.size()) << '\n';
  else
    std::cout << pg::formatTable(total, results.size());
  return frame_errors.empty() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
