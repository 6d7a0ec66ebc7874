#pragma once
// The occupancy-grid options shared by pcl_greenseg (-grid), pcl_greenseg_costmap and
// pcl_greenseg_grid_eval: one parser, one set of names and defaults.
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/mapping/occupancy_grid.h"
#include "pcl_greenseg/mapping/occupancy_grid_builder.h"
#include "tool_common.h"

namespace pcl_greenseg::tools {

struct GridSettings {
  GridGeometry geometry;  ///< in base_link (one frame) or the world (rolling costmap)
  int min_obstacle_points = 3;
  int min_ground_points = 1;
  double inflation_radius = 0.0;
  double robot_height = 0.5;  ///< H_robot: pcl_greenseg passes its -robot_height
};

/// -grid_resolution, -grid_size, -grid_origin, -grid_min_obstacle_points,
/// -grid_min_ground_points, -grid_inflation, and -robot_height when `robot_height` (tools
/// without GreenSeg's parameters; pcl_greenseg has it as H_robot already).
std::vector<OptionSpec> gridOptions(bool robot_height);

/// A real-valued option; `out` keeps its value when the option is absent.
bool parseRealOption(const Arguments& arguments, const std::string& name, double& out,
                     std::string& error);

/// Reads the gridOptions() into `settings` (absent options keep its values; -grid_origin
/// defaults to the robot at the centre) and validates the whole: one-line `error` on a bad
/// value, a resolution <= 0, more than 1e8 cells.
bool parseGridOptions(const Arguments& arguments, GridSettings& settings, std::string& error);

/// A builder set up from `settings` (pose: identity).
OccupancyGridBuilder<pcl::PointXYZL> makeGridBuilder(const GridSettings& settings);

/// A labelled cloud as the tools write it: x y z and the `label` field decoded from `scheme`
/// (organization kept). One-line `error` naming the file.
bool loadLabelledCloud(const std::string& path, LabelScheme scheme,
                       pcl::PointCloud<pcl::PointXYZL>& cloud, std::string& error);

/// saveMapServer, then the PNG preview beside it when `preview` (same name, .png).
bool saveGridFiles(const std::string& yaml_path, const OccupancyGrid& grid, bool preview,
                   std::string& error);

}  // namespace pcl_greenseg::tools
