#pragma once
// Where the tools that work on sequences (pcl_greenseg_ground_truth, pcl_greenseg_costmap)
// get the robot's poses from.
#include <string>
#include <vector>

#include "pcl_greenseg/io/tum_trajectory.h"
#include "tool_common.h"

namespace pcl_greenseg::tools {

/// -trajectory, -camera_trajectory and -extrinsics_file, for the help text.
std::vector<OptionSpec> poseOptions();

/// base_link poses in the world, one per frame: -trajectory T (TUM, base_link), or
/// -camera_trajectory F with the mount -extrinsics_file E (world_T_base = world_T_cam *
/// inverse(base_T_cam)). `source` names the file read, for messages.
bool loadBasePoses(const Arguments& arguments, std::vector<TumPose>& poses, std::string& source,
                   std::string& error);

}  // namespace pcl_greenseg::tools
