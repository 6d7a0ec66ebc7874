#include "pose_source.h"

#include "pcl_greenseg/io/extrinsics.h"

namespace pcl_greenseg::tools {

std::vector<OptionSpec> poseOptions() {
  return {
      {"-trajectory", "T", "TUM file, one base_link pose in the world per cloud", ""},
      {"-camera_trajectory", "F", "TUM file of camera (optical) poses, instead of -trajectory", ""},
      {"-extrinsics_file", "E", "camera optical -> base_link, with -camera_trajectory", ""},
  };
}

bool loadBasePoses(const Arguments& arguments, std::vector<TumPose>& poses, std::string& source,
                   std::string& error) {
  const auto base = arguments.value("-trajectory");
  const auto camera = arguments.value("-camera_trajectory");
  const auto mount = arguments.value("-extrinsics_file");
  if (base.has_value() == camera.has_value()) {
    error = "give either -trajectory or -camera_trajectory (with -extrinsics_file)";
    return false;
  }
  if (camera.has_value() != mount.has_value()) {
    error = "-camera_trajectory and -extrinsics_file go together";
    return false;
  }
  source = base ? *base : *camera;
  if (!loadTumTrajectory(source, poses, error)) return false;
  if (!mount) return true;
  Extrinsics base_T_cam = Extrinsics::Identity();
  if (!loadExtrinsicsFile(*mount, base_T_cam, error)) return false;
  for (TumPose& pose : poses) pose.pose = pose.pose * base_T_cam.inverse();
  return true;
}

}  // namespace pcl_greenseg::tools
