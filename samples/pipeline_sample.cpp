// The whole of GreenSeg in a few lines: load a cloud, say where the camera is, segment.
//
//   greenseg_pipeline_sample cloud.pcd [x,y,z,roll,pitch,yaw]
//
// The cloud is in the camera's optical frame; the pose (metres, degrees, pitch > 0 looks
// down) is the camera's in base_link. Default: 0.5 m up, pitched 30 degrees down, as the
// paper's robot.

#include <cstdio>
#include <string>

#include <pcl_greenseg/io/extrinsics.h>
#include <pcl_greenseg/io/pcd_io.h>
#include <pcl_greenseg/segmentation/greenseg_pipeline.h>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s cloud.pcd [x,y,z,roll,pitch,yaw]\n", argv[0]);
    return 1;
  }
  std::string error;
  pcl_greenseg::PCDCloud file;
  pcl::PointCloud<pcl::PointXYZL> cloud;
  if (!pcl_greenseg::loadPCD(argv[1], file, error) ||
      !pcl_greenseg::toXYZL(file.blob, cloud, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  pcl_greenseg::Extrinsics camera_to_base = pcl_greenseg::fromXyzRpy(0.0, 0.0, 0.5, 0.0, 30.0, 0.0);
  if (argc > 2 && !pcl_greenseg::parseXyzRpy(argv[2], camera_to_base, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }

  pcl_greenseg::GreenSegParameters parameters;  // Table 2 of the paper
  pcl_greenseg::GreenSegPipeline pipeline(parameters);
  pipeline.setExtrinsics(camera_to_base.cast<float>());
  pcl_greenseg::GreenSegResult result;
  pipeline.compute(cloud, result);

  std::printf("%s\n", result.summary().c_str());
  std::printf("obstacle cloud for the costmap: %zu points\n", result.obstacleCloud().size());
  return 0;
}
