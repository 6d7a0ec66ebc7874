// pcl_greenseg_grid_eval: scores the occupancy grids of labelled clouds against the grids of
// the exact labels, counting the obstacle cells a planner would be told are free.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "grid_options.h"
#include "pcl_greenseg/evaluation/grid_evaluation.h"
#include "tool_common.h"

namespace gs = pcl_greenseg;
namespace tools = pcl_greenseg::tools;

namespace {

constexpr const char* kTool = "pcl_greenseg_grid_eval";

std::vector<tools::OptionSpec> options() {
  std::vector<tools::OptionSpec> list = {
      {"-h", "", "print this help", ""},
      {"-truth_dir", "D", "truth clouds (label field, greenseg numbering), same names", ""},
      {"-compare", "name=dir,...", "labelled clouds in base_link of each method", ""},
      tools::labelSchemeOption(),
  };
  return tools::join(list, tools::gridOptions(true));
}

struct Method {
  std::string name;
  std::string folder;
};

bool parseMethods(const std::string& text, std::vector<Method>& methods, std::string& error) {
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    const std::size_t equals = item.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == item.size()) {
      error = "-compare item '" + item + "' is not name=dir";
      return false;
    }
    methods.push_back({item.substr(0, equals), item.substr(equals + 1)});
    start = comma + 1;
  }
  return true;
}

/// The prediction's points with the truth's labels, where the prediction labelled them:
/// both grids cover the same points, so the scores measure the labels alone.
bool truthOnPrediction(const pcl::PointCloud<pcl::PointXYZL>& predicted,
                       const pcl::PointCloud<pcl::PointXYZL>& truth,
                       pcl::PointCloud<pcl::PointXYZL>& out, std::string& error) {
  if (predicted.size() != truth.size()) {
    error = "the prediction has " + std::to_string(predicted.size()) + " points, the truth " +
            std::to_string(truth.size());
    return false;
  }
  out = predicted;
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i].label = predicted[i].label == gs::toValue(gs::Label::kUnknown) ? predicted[i].label
                                                                          : truth[i].label;
  return true;
}

std::string ratio(double value) {
  char text[16];
  std::snprintf(text, sizeof(text), "%.4f", value);
  return std::isfinite(value) ? text : "n/a";
}

int run(int argc, char** argv) {
  const tools::ToolSpec spec{
      kTool, "-truth_dir D -compare name=dir,... [options]",
      "Builds each frame's occupancy grid (OccupancyGridBuilder, base_link, robot at\n"
      "the origin) from every method's labels and from the truth labels on the same\n"
      "points, and prints per method: occupied-cell recall and precision and the\n"
      "truth-occupied cells predicted free within 1, 2 and 3 m of the robot (cells the\n"
      "robot would drive into), summed over the frames.",
      options(), 0};
  std::vector<std::string> positional;
  if (const auto status = tools::parseCommandLine(spec, argc, argv, positional)) return *status;
  std::string error;
  const tools::Arguments arguments(argc, argv);
  const auto truth_dir = arguments.value("-truth_dir");
  const auto compare = arguments.value("-compare");
  if (!truth_dir || !compare)
    return tools::fail(kTool, "need -truth_dir D -compare name=dir,... (see -h)");
  std::vector<Method> methods;
  tools::GridSettings grid;
  gs::LabelScheme scheme = gs::LabelScheme::kGreenSeg;
  if (!parseMethods(*compare, methods, error) || !tools::parseGridOptions(arguments, grid, error) ||
      !tools::parseLabelScheme(arguments, scheme, error))
    return tools::fail(kTool, error);
  std::vector<std::string> truth_files;
  if (!tools::listPCDFiles(*truth_dir, truth_files, error)) return tools::fail(kTool, error);
  if (truth_files.empty()) return tools::fail(kTool, *truth_dir + ": no .pcd files");

  std::cout << "| method | frames | occupied recall | occupied precision | obstacle cells called "
               "free within 1 m | 2 m | 3 m | truth occupied within 1 / 2 / 3 m |\n"
               "|---|---|---|---|---|---|---|---|\n";
  auto builder = tools::makeGridBuilder(grid);
  auto predicted = pcl::make_shared<pcl::PointCloud<pcl::PointXYZL>>();
  auto truth = pcl::make_shared<pcl::PointCloud<pcl::PointXYZL>>();
  auto truth_here = pcl::make_shared<pcl::PointCloud<pcl::PointXYZL>>();
  gs::OccupancyGrid predicted_grid;
  gs::OccupancyGrid truth_grid;
  for (const Method& method : methods) {
    gs::GridEvaluation evaluation;
    for (const std::string& truth_file : truth_files) {
      const std::string file = tools::joinPath(method.folder, tools::baseName(truth_file));
      if (!tools::loadLabelledCloud(file, scheme, *predicted, error) ||
          !tools::loadLabelledCloud(truth_file, gs::LabelScheme::kGreenSeg, *truth, error))
        return tools::fail(kTool, error);
      if (!truthOnPrediction(*predicted, *truth, *truth_here, error))
        return tools::fail(kTool, file + ": " + error);
      builder.setInputCloud(predicted);
      const bool built = builder.compute(predicted_grid);
      builder.setInputCloud(truth_here);
      if (!built || !builder.compute(truth_grid) ||
          !evaluation.add(predicted_grid, truth_grid, 0.0, 0.0, error))
        return tools::fail(kTool, file + ": cannot build or compare the grids " + error);
    }
    std::cout << "| " << method.name << " | " << evaluation.frames() << " | "
              << ratio(evaluation.occupiedRecall()) << " | "
              << ratio(evaluation.occupiedPrecision()) << " | " << evaluation.calledFree(0) << " | "
              << evaluation.calledFree(1) << " | " << evaluation.calledFree(2) << " | "
              << evaluation.truthOccupiedWithin(0) << " / " << evaluation.truthOccupiedWithin(1)
              << " / " << evaluation.truthOccupiedWithin(2) << " |\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
