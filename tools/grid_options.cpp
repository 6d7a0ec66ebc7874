#include "grid_options.h"

#include "pcl_greenseg/evaluation/evaluation.h"
#include "pcl_greenseg/io/parameters_io.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "pcl_greenseg/mapping/map_server_io.h"

namespace pcl_greenseg::tools {

namespace {

/// "a" or "a,b": numbers separated by commas.
bool parseNumberList(const std::string& text, std::vector<double>& values) {
  values.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    double value = 0.0;
    if (!parseNumber(text.substr(start, comma - start), value)) return false;
    values.push_back(value);
    if (comma == std::string::npos) return true;
    start = comma + 1;
  }
}

}  // namespace

bool parseRealOption(const Arguments& arguments, const std::string& name, double& out,
                     std::string& error) {
  const auto text = arguments.value(name);
  if (!text) return true;
  if (!parseNumber(*text, out)) {
    error = name + " '" + *text + "' is not a number";
    return false;
  }
  return true;
}

std::vector<OptionSpec> gridOptions(bool robot_height) {
  std::vector<OptionSpec> list = {
      {"-grid_resolution", "m", "occupancy grid cell side", "0.05"},
      {"-grid_size", "m", "grid extent, a square (or -grid_size x,y)", "10"},
      {"-grid_origin", "x,y", "lower-left corner of the grid", "-size/2,-size/2: robot centred"},
      {"-grid_min_obstacle_points", "N", "obstacle points that make a cell occupied", "3"},
      {"-grid_min_ground_points", "N", "ground points that make a cell free", "1"},
      {"-grid_inflation", "m", "inflate occupied cells by the robot's radius", "0"},
  };
  if (robot_height)
    list.push_back(
        {"-robot_height", "m", "H_robot: obstacle points above it do not block a cell", "0.5"});
  return list;
}

bool parseGridOptions(const Arguments& arguments, GridSettings& settings, std::string& error) {
  GridGeometry& g = settings.geometry;
  if (!parseRealOption(arguments, "-grid_resolution", g.resolution, error) ||
      !parseRealOption(arguments, "-grid_inflation", settings.inflation_radius, error) ||
      !parseRealOption(arguments, "-robot_height", settings.robot_height, error))
    return false;
  if (const auto size = arguments.value("-grid_size")) {
    std::vector<double> values;
    if (!parseNumberList(*size, values) || values.empty() || values.size() > 2) {
      error = "-grid_size '" + *size + "' is not one or two numbers (m)";
      return false;
    }
    g.size_x = values[0];
    g.size_y = values.back();
  }
  g.origin_x = -0.5 * g.size_x;
  g.origin_y = -0.5 * g.size_y;
  if (const auto origin = arguments.value("-grid_origin")) {
    std::vector<double> values;
    if (!parseNumberList(*origin, values) || values.size() != 2) {
      error = "-grid_origin '" + *origin + "' is not x,y (m)";
      return false;
    }
    g.origin_x = values[0];
    g.origin_y = values[1];
  }
  if (!parseCount(arguments, "-grid_min_obstacle_points", 1, 1 << 30, settings.min_obstacle_points,
                  error) ||
      !parseCount(arguments, "-grid_min_ground_points", 1, 1 << 30, settings.min_ground_points,
                  error))
    return false;
  const std::string problem = makeGridBuilder(settings).validateSettings();
  if (!problem.empty()) {
    error = problem;
    return false;
  }
  return true;
}

OccupancyGridBuilder<pcl::PointXYZL> makeGridBuilder(const GridSettings& settings) {
  OccupancyGridBuilder<pcl::PointXYZL> builder;
  builder.setGeometry(settings.geometry);
  builder.setMinObstaclePoints(settings.min_obstacle_points);
  builder.setMinGroundPoints(settings.min_ground_points);
  builder.setInflationRadius(settings.inflation_radius);
  builder.setRobotHeight(settings.robot_height);
  return builder;
}

bool loadLabelledCloud(const std::string& path, LabelScheme scheme,
                       pcl::PointCloud<pcl::PointXYZL>& cloud, std::string& error) {
  PCDCloud pcd;
  std::vector<std::uint32_t> labels;
  if (!loadPCD(path, pcd, error) || !toXYZL(pcd.blob, cloud, error) ||
      !readLabelField(pcd.blob, "label", labels, error)) {
    if (error.find(path) == std::string::npos) error = path + ": " + error;
    return false;
  }
  for (std::size_t i = 0; i < labels.size(); ++i)
    cloud[i].label = toValue(decodeLabel(labels[i], scheme));
  return true;
}

bool saveGridFiles(const std::string& yaml_path, const OccupancyGrid& grid, bool preview,
                   std::string& error) {
  if (!saveMapServer(yaml_path, grid, error)) return false;
  if (!preview) return true;
  return saveGridPreviewPng(yaml_path.substr(0, yaml_path.size() - 5) + ".png", grid, error);
}

}  // namespace pcl_greenseg::tools
