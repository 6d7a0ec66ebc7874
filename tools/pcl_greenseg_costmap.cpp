// pcl_greenseg_costmap: a rolling local costmap over a sequence of labelled clouds (the
// paper's Sec. 5 future work), written as map_server YAML + PGM pairs a navigation stack loads.
#include <iostream>
#include <string>
#include <vector>

#include "grid_options.h"
#include "pcl_greenseg/mapping/rolling_costmap.h"
#include "pose_source.h"
#include "tool_common.h"

namespace gs = pcl_greenseg;
namespace tools = pcl_greenseg::tools;

namespace {

constexpr const char* kTool = "pcl_greenseg_costmap";

std::vector<tools::OptionSpec> options() {
  std::vector<tools::OptionSpec> list = {
      {"-h", "", "print this help", ""},
      {"-input_dir", "D", "labelled clouds in base_link (pcl_greenseg outputs), sorted = time", ""},
      {"-output_dir", "D", "one <name>.yaml + <name>.pgm map per frame (the map after it)", ""},
      {"-decay_time", "s", "e-folding time of a cell's evidence", "2"},
      {"-png", "", "also write a colour preview <name>.png per frame", ""},
      tools::labelSchemeOption(),
  };
  list = tools::join(list, tools::poseOptions());
  return tools::join(list, tools::gridOptions(true));
}

bool parseSettings(const tools::Arguments& arguments, tools::GridSettings& grid,
                   gs::RollingCostmapSettings& costmap, std::string& error) {
  if (arguments.has("-grid_origin")) {
    error = "-grid_origin does not apply: the rolling window follows the robot";
    return false;
  }
  if (!tools::parseRealOption(arguments, "-decay_time", costmap.decay_time, error) ||
      !tools::parseGridOptions(arguments, grid, error))
    return false;
  if (grid.geometry.size_x != grid.geometry.size_y) {
    error = "-grid_size: the rolling window is a square (one number)";
    return false;
  }
  costmap.resolution = grid.geometry.resolution;
  costmap.size = grid.geometry.size_x;
  error = gs::validate(costmap);
  return error.empty();
}

int run(int argc, char** argv) {
  const tools::ToolSpec spec{
      kTool, "-input_dir D -trajectory T -output_dir D [options]",
      "Fuses labelled clouds with their poses into a local costmap that follows\n"
      "the robot (world frame, cells aligned to the world): each frame marks cells\n"
      "occupied (obstacle points up to -robot_height) or free (ground, no obstacle),\n"
      "evidence decays with time so that moved obstacles clear. Writes the map after\n"
      "every frame as map_server YAML + PGM (occupied 0, free 254, unknown 205).",
      options(), 0};
  std::vector<std::string> positional;
  if (const auto status = tools::parseCommandLine(spec, argc, argv, positional)) return *status;
  std::string error;
  const tools::Arguments arguments(argc, argv);
  const auto input_dir = arguments.value("-input_dir");
  const auto output_dir = arguments.value("-output_dir");
  if (!input_dir || !output_dir)
    return tools::fail(kTool, "need -input_dir D -output_dir D and a trajectory (see -h)");
  tools::GridSettings grid;
  gs::RollingCostmapSettings costmap_settings;
  gs::LabelScheme scheme = gs::LabelScheme::kGreenSeg;
  if (!parseSettings(arguments, grid, costmap_settings, error) ||
      !tools::parseLabelScheme(arguments, scheme, error))
    return tools::fail(kTool, error);

  std::vector<std::string> files;
  if (!tools::listPCDFiles(*input_dir, files, error)) return tools::fail(kTool, error);
  if (files.empty()) return tools::fail(kTool, *input_dir + ": no .pcd files");
  std::vector<gs::TumPose> poses;
  std::string trajectory;
  if (!tools::loadBasePoses(arguments, poses, trajectory, error)) return tools::fail(kTool, error);
  if (poses.size() != files.size())
    return tools::fail(kTool, *input_dir + " has " + std::to_string(files.size()) + " clouds but " +
                                  trajectory + " has " + std::to_string(poses.size()) + " poses");
  if (!tools::ensureFolder(*output_dir, error)) return tools::fail(kTool, error);

  tools::installInterruptHandler();
  gs::RollingCostmap costmap(costmap_settings);
  auto builder = tools::makeGridBuilder(grid);
  builder.setInflationRadius(0.0);  // inflation belongs to the fused map, not to the evidence
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZL>>();
  gs::OccupancyGrid observation;
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (tools::interruptSignal() != 0) return tools::interrupted(kTool, k, files.size());
    if (!tools::loadLabelledCloud(files[k], scheme, *cloud, error))
      return tools::fail(kTool, error);
    builder.setInputCloud(cloud);
    builder.setGeometry(costmap.windowAround(poses[k].pose));
    builder.setPose(poses[k].pose);
    if (!builder.compute(observation) || !costmap.integrate(observation, poses[k].timestamp, error))
      return tools::fail(kTool, tools::baseName(files[k]) + ": " +
                                    (error.empty() ? "cannot build the grid" : error));
    gs::OccupancyGrid map = costmap.grid();
    gs::inflate(map, grid.inflation_radius);
    std::string name = tools::baseName(files[k]);
    name.resize(name.size() - 4);  // without ".pcd"
    if (!tools::saveGridFiles(tools::joinPath(*output_dir, name + ".yaml"), map,
                              arguments.has("-png"), error))
      return tools::fail(kTool, error);
    std::size_t occupied = 0, free = 0;
    for (const auto cell : map.data) {
      occupied += cell == gs::kCellOccupied;
      free += cell == gs::kCellFree;
    }
    std::cout << name << ": " << map.width << " x " << map.height << " cells, occupied " << occupied
              << " free " << free << " unknown " << map.size() - occupied - free << std::endl;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
