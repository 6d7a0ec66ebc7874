// Scores predicted labels against truth labels (Eqs. 22-25), for one pair of clouds or
// micro-averaged over two folders of same-name clouds.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>

#include <nlohmann/json.hpp>

#include "pcl_greenseg/evaluation/depth_band_evaluation.h"
#include "pcl_greenseg/evaluation/disagreement.h"
#include "pcl_greenseg/evaluation/evaluation.h"
#include "pcl_greenseg/evaluation/evaluation_report.h"
#include "pcl_greenseg/io/parameters_io.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "tool_common.h"

namespace fs = std::filesystem;
namespace pg = pcl_greenseg;
namespace tools = pcl_greenseg::tools;
using tools::OptionSpec;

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
    {"-compare", "name=dir[:times.jsonl],...",
     "compare methods: each dir against -truth_dir; times = pcl_greenseg -json output", ""},
    {"-base", "name", "-compare: the Base column of the paper's table", "the first method"},
    {"-ours", "name", "-compare: the Ours column of the paper's table", "greenseg, else the last"},
    {"-depth_bands", "e1,e2,...",
     "also score by truth depth: bands [0,e1), [e1,e2), ... [en,inf) m", ""},
    {"-config", "file", "-depth_bands: parameters the prediction was made with", "Table 2"},
    {"-versus", "file|dir",
     "a second labelling (a dir with -pred_dir): which one the truth sides with where they differ",
     ""},
};

constexpr const char* kDescription =
    "Per-class precision, recall, F1 and IoU over {ground, obstacle, above, noise}, their\n"
    "mean over the classes present in the truth, the confusion matrix and the share of\n"
    "obstacle points predicted ground, and the overall label agreement (evaluated points\n"
    "predicted in their truth class). Truth points the truth map leaves out are ignored.\n"
    "Two labellings of one frame compare the same way: pcl_greenseg_eval a.pcd b.pcd gives\n"
    "their agreement on b's labelled points and the IoU of their ground.\n"
    "With -pred_dir/-truth_dir the frames' confusion matrices are summed (micro-average);\n"
    "a frame that fails is reported on stderr and left out, and the exit status is 1.\n"
    "With -compare (and -truth_dir) several methods' folders are scored the same way and\n"
    "printed as one Markdown row per method plus the paper's Base vs Ours table (Tables\n"
    "3-6: per class P, R, F1, IoU, the Mean and the relative Improvement); -csv then holds\n"
    "every method's per-frame scores.\n"
    "-depth_bands adds a table by depth along the truth camera's optical axis (from the\n"
    "truth cloud's VIEWPOINT) and, for pcl_greenseg outputs, which verification test\n"
    "(|N_i| < n_neighbors, Eq. 14, Eq. 16, region growing) took each band's lost ground.\n"
    "-versus scores a second labelling of the same frames only where the two differ: whose\n"
    "label the truth is there, and the truth obstacles each alone calls ground (a fast path\n"
    "against its reference, when the reference is not the truth either).";

struct Options {
  pg::TruthMap truth_map;
  pg::LabelScheme scheme = pg::LabelScheme::kGreenSeg;
  std::string truth_field = "label";
  std::string pred_field = "label";
  pg::DepthBandEvaluation* depth_bands = nullptr;  ///< also filled when set
  std::string versus;                              ///< -versus: a file, or a dir with -pred_dir
  pg::Disagreement* disagreement = nullptr;        ///< also filled when set (-versus)
};

struct FramePaths {
  std::string name;
  std::string predicted;
  std::string truth;
  std::string versus;  ///< the second labelling, with -versus
};

bool evaluateFrame(const FramePaths& frame, const Options& options, pg::ConfusionMatrix& matrix,
                   std::string& error) {
  pg::PCDCloud predicted, truth;
  if (!pg::loadPCD(frame.predicted, predicted, error) || !pg::loadPCD(frame.truth, truth, error))
    return false;
  std::string why;
  pg::ConfusionMatrix frame_matrix;
  // -versus first: a frame that fails it must not have entered the depth bands either.
  pg::Disagreement frame_disagreement;
  if (options.disagreement != nullptr) {
    pg::PCDCloud versus;
    if (!pg::loadPCD(frame.versus, versus, error)) return false;
    if (!pg::compareClouds(truth.blob, options.truth_field, options.truth_map, predicted.blob,
                           versus.blob, options.pred_field, options.scheme, frame_disagreement,
                           why)) {
      error = frame.predicted + " vs " + frame.versus + ": " + why;
      return false;
    }
  }
  if (!pg::evaluateClouds(truth.blob, options.truth_field, options.truth_map, predicted.blob,
                          options.pred_field, options.scheme, frame_matrix, why) ||
      (options.depth_bands != nullptr &&
       !options.depth_bands->addFrame(truth.blob, truth.sensor_origin, truth.sensor_orientation,
                                      options.truth_field, options.truth_map, predicted.blob,
                                      options.pred_field, options.scheme, why))) {
    error = frame.predicted + " vs " + frame.truth + ": " + why;
    return false;
  }
  matrix = frame_matrix;
  if (options.disagreement != nullptr) *options.disagreement += frame_disagreement;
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
    frames.push_back({name, (fs::path(pred_dir) / name).string(), truth.string(), ""});
  }
  return true;
}

/// One frame folder scored against truth_dir; false only when nothing could be scored.
bool evaluateFolder(const std::string& pred_dir, const std::string& truth_dir,
                    const Options& options, std::vector<pg::FrameEvaluation>& results,
                    pg::ConfusionMatrix& total, std::vector<std::string>& frame_errors,
                    std::string& error) {
  std::vector<FramePaths> frames;
  if (!listFrames(pred_dir, truth_dir, frames, frame_errors, error)) return false;
  for (FramePaths& frame : frames) {
    if (options.disagreement != nullptr)
      frame.versus = (fs::path(options.versus) / frame.name).string();
    pg::ConfusionMatrix matrix;
    if (!evaluateFrame(frame, options, matrix, error)) {
      frame_errors.push_back("frame " + frame.name + ": " + error);
      continue;
    }
    total += matrix;
    results.push_back({frame.name, matrix});
  }
  if (results.empty() && frame_errors.empty()) {
    error = "no .pcd in " + pred_dir;
    return false;
  }
  return !results.empty();
}

/// Median of the "timings_ms"."total" of every line of pcl_greenseg -json output.
bool medianTotalMs(const std::string& path, double& median, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "cannot read " + path;
    return false;
  }
  std::vector<double> totals;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const auto json = nlohmann::json::parse(line, nullptr, false);
    if (json.is_discarded() || !json.contains("timings_ms") ||
        !json["timings_ms"].contains("total") || !json["timings_ms"]["total"].is_number()) {
      error = path + ":" + std::to_string(number) + ": no timings_ms.total (pcl_greenseg -json?)";
      return false;
    }
    totals.push_back(json["timings_ms"]["total"].get<double>());
  }
  if (totals.empty()) {
    error = path + ": no frames";
    return false;
  }
  std::sort(totals.begin(), totals.end());
  const std::size_t n = totals.size();
  median = n % 2 == 1 ? totals[n / 2] : 0.5 * (totals[n / 2 - 1] + totals[n / 2]);
  return true;
}

/// The -json report with a "versus" object: the Disagreement of the prediction (first) and
/// -versus (second).
std::string withVersus(const std::string& report, const pg::Disagreement& d) {
  auto json = nlohmann::ordered_json::parse(report);
  const double agreement = d.agreement();
  json["versus"] = {{"compared", d.compared()},
                    {"differing", d.differing()},
                    {"agreement", std::isnan(agreement) ? nlohmann::ordered_json()
                                                        : nlohmann::ordered_json(agreement)},
                    {"prediction_right", d.firstRight()},
                    {"versus_right", d.secondRight()},
                    {"neither_right", d.neitherRight()},
                    {"obstacles_missed_by_prediction_only", d.missedByFirstOnly()},
                    {"obstacles_missed_by_versus_only", d.missedBySecondOnly()}};
  return json.dump(2);
}

/// -compare name=dir[:times.jsonl],... against truth_dir.
int runCompare(const std::string& spec, const std::string& truth_dir, const Options& options,
               const std::string& base_name, const std::string& ours_name, const std::string& csv) {
  std::vector<pg::MethodEvaluation> methods;
  std::vector<std::string> frame_errors;
  std::string error;
  std::stringstream items(spec);
  for (std::string item; std::getline(items, item, ',');) {
    const auto equals = item.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == item.size())
      return tools::fail(kTool, "-compare: '" + item + "' is not name=dir[:times.jsonl]");
    pg::MethodEvaluation method;
    method.name = item.substr(0, equals);
    std::string dir = item.substr(equals + 1), times;
    if (const auto colon = dir.find(':'); colon != std::string::npos) {
      times = dir.substr(colon + 1);
      dir.resize(colon);
    }
    method.median_ms = std::numeric_limits<double>::quiet_NaN();
    if (!times.empty() && !medianTotalMs(times, method.median_ms, error))
      return tools::fail(kTool, error);
    std::vector<std::string> errors;
    if (!evaluateFolder(dir, truth_dir, options, method.frames, method.total, errors, error))
      return tools::fail(kTool, method.name + ": " + (errors.empty() ? error : errors.front()));
    for (const auto& e : errors) frame_errors.push_back(method.name + ": " + e);
    methods.push_back(std::move(method));
  }
  if (methods.size() < 2) return tools::fail(kTool, "-compare needs at least two methods");
  auto find = [&](const std::string& name) -> const pg::MethodEvaluation* {
    for (const auto& m : methods)
      if (m.name == name) return &m;
    return nullptr;
  };
  const pg::MethodEvaluation* base = base_name.empty() ? &methods.front() : find(base_name);
  const pg::MethodEvaluation* ours = !ours_name.empty()
                                         ? find(ours_name)
                                         : (find("greenseg") ? find("greenseg") : &methods.back());
  if (base == nullptr || ours == nullptr)
    return tools::fail(kTool, "-base/-ours '" + (base ? ours_name : base_name) +
                                  "' is not one of the -compare names");
  for (const std::string& e : frame_errors) tools::fail(kTool, e);
  if (!csv.empty() && !pg::writeTextFileAtomic(csv, pg::formatComparisonCsv(methods), error))
    return tools::fail(kTool, error);
  std::cout << pg::formatMethodTable(methods) << '\n'
            << pg::formatPaperTable(*base, *ours) << "\nframes: " << methods.front().frames.size()
            << " (micro-averaged); binary = ground vs everything else\n";
  return frame_errors.empty() ? 0 : 1;
}

int run(int argc, char** argv) {
  if (pcl::console::find_switch(argc, argv, "-h") ||
      pcl::console::find_switch(argc, argv, "--help")) {
    tools::printHelp(std::cout, kTool, "predicted.pcd truth.pcd [options]", kDescription, kOptions);
    return 0;
  }
  std::vector<std::string> positional;
  std::string error;
  if (!tools::checkArguments(argc, argv, kOptions, positional, error))
    return tools::fail(kTool, error);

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
  std::string compare, base_name, ours_name;
  pcl::console::parse_argument(argc, argv, "-compare", compare);
  pcl::console::parse_argument(argc, argv, "-base", base_name);
  pcl::console::parse_argument(argc, argv, "-ours", ours_name);

  std::string depth_bands_text, config;
  pcl::console::parse_argument(argc, argv, "-depth_bands", depth_bands_text);
  pcl::console::parse_argument(argc, argv, "-config", config);
  std::optional<pg::DepthBandEvaluation> depth_bands;
  if (!depth_bands_text.empty()) {
    if (!compare.empty() || json)
      return tools::fail(kTool,
                         "-depth_bands goes with a file pair or -pred_dir, not -compare or -json");
    std::vector<double> edges;
    std::stringstream list(depth_bands_text);
    for (std::string item; std::getline(list, item, ',');) {
      double edge = 0.0;
      if (!pg::parseNumber(item, edge))
        return tools::fail(kTool, "-depth_bands: '" + item + "' is no number");
      edges.push_back(edge);
    }
    if (!pg::DepthBandEvaluation::validEdges(edges, error))
      return tools::fail(kTool, "-depth_bands " + depth_bands_text + ": " + error);
    pg::GreenSegParameters thresholds;
    if (!config.empty() && !pg::loadParameters(config, thresholds, error))
      return tools::fail(kTool, error);
    depth_bands.emplace(edges, thresholds);
    options.depth_bands = &*depth_bands;
  } else if (!config.empty()) {
    return tools::fail(kTool, "-config goes with -depth_bands");
  }

  const auto map = pg::truthMapFromString(truth_map);
  if (!map)
    return tools::fail(
        kTool, "unknown -truth_map " + truth_map + " (greenseg, reference, groundfloor, mosd)");
  options.truth_map = *map;
  const auto label_scheme = pg::labelSchemeFromString(scheme);
  if (!label_scheme)
    return tools::fail(kTool,
                       "unknown -label_scheme " + scheme + " (greenseg, reference, groundfloor)");
  options.scheme = *label_scheme;

  std::string versus;
  pcl::console::parse_argument(argc, argv, "-versus", versus);
  pg::Disagreement disagreement;
  if (!versus.empty()) {
    if (!compare.empty())
      return tools::fail(kTool, "-versus goes with a file pair or -pred_dir, not -compare");
    std::error_code ec;
    if (!pred_dir.empty() && !fs::is_directory(versus, ec))
      return tools::fail(kTool, "-versus " + versus + " is no directory (it goes with -pred_dir)");
    options.versus = versus;
    options.disagreement = &disagreement;
  }

  if (!compare.empty()) {
    if (truth_dir.empty() || !pred_dir.empty() || !positional.empty() || json)
      return tools::fail(kTool, "-compare takes -truth_dir and no -pred_dir, -json or file names");
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return runCompare(compare, truth_dir, options, base_name, ours_name, csv);
  }
  if (!base_name.empty() || !ours_name.empty())
    return tools::fail(kTool, "-base and -ours go with -compare");

  std::vector<std::string> frame_errors;
  std::vector<pg::FrameEvaluation> results;
  pg::ConfusionMatrix total;
  // PCL's reader logs its own complaints; loadPCD already reports one line per failure.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  if (!pred_dir.empty() || !truth_dir.empty()) {
    if (pred_dir.empty() || truth_dir.empty())
      return tools::fail(kTool, "-pred_dir and -truth_dir go together");
    if (!positional.empty())
      return tools::fail(kTool, "give either two files or -pred_dir/-truth_dir");
    const bool scored =
        evaluateFolder(pred_dir, truth_dir, options, results, total, frame_errors, error);
    for (const std::string& e : frame_errors) tools::fail(kTool, e);
    if (!scored) return frame_errors.empty() ? tools::fail(kTool, error) : 1;
  } else {
    if (positional.size() != 2) return tools::fail(kTool, "need predicted.pcd truth.pcd (see -h)");
    const FramePaths frame{fs::path(positional[0]).filename().string(), positional[0],
                           positional[1], versus};
    pg::ConfusionMatrix matrix;
    if (!evaluateFrame(frame, options, matrix, error)) return tools::fail(kTool, error);
    total += matrix;
    results.push_back({frame.name, matrix});
  }

  if (!csv.empty() && !pg::writeTextFileAtomic(csv, pg::formatCsv(results, total), error))
    return tools::fail(kTool, error);
  if (json && options.disagreement != nullptr)
    std::cout << withVersus(pg::formatJson(total, results.size()), disagreement) << '\n';
  else if (json)
    std::cout << pg::formatJson(total, results.size()) << '\n';
  else
    std::cout << pg::formatTable(total, results.size());
  if (depth_bands) std::cout << "\nby depth:\n\n" << depth_bands->format();
  if (options.disagreement != nullptr && !json)
    std::cout << '\n' << pg::formatDisagreement(disagreement, "the prediction", "-versus");
  return frame_errors.empty() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
