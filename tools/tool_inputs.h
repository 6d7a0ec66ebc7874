#pragma once

// Reading a tool's inputs: PCD frames as PointXYZL, folders of frames, the camera pose.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"

namespace pcl_greenseg::tools {

/// A loaded input frame: the file as read, and its x y z as PointXYZL (labels 0).
struct Frame {
  PCDCloud pcd;
  pcl::PointCloud<pcl::PointXYZL>::Ptr cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZL>>();
  double load_ms = 0.0;
};
/// loadPCD + toXYZL; prints PCL's "Loading file [done, N ms : M points]" when `verbose`.
bool loadFrame(const std::string& path, Frame& frame, std::string& error, bool verbose = true);

/// The camera pose recorded in a PCD VIEWPOINT, when it is not the default identity.
std::optional<Eigen::Isometry3f> viewpointPose(const PCDCloud& pcd);

/// Sorted `.pcd` files of a folder; error if the folder cannot be read.
bool listPCDFiles(const std::string& folder, std::vector<std::string>& files, std::string& error);

/// Sets where the camera of `frame` is: the extrinsics of Eq. 1 when given, else the
/// VIEWPOINT of a cloud already in base_link (as this project's tools write it).
void setFramePose(GreenSegPipeline& pipeline, const Frame& frame,
                  const std::optional<Extrinsics>& extrinsics);

/// pcl::fromPCLPointCloud2 without its empty-cloud undefined behaviour (PCL 1.13 binds a
/// reference to &cloud[0] of the empty output; UBSan stops there).
template <typename PointT>
void fromBlob(const pcl::PCLPointCloud2& blob, pcl::PointCloud<PointT>& cloud) {
  if (static_cast<std::uint64_t>(blob.width) * blob.height == 0) {
    cloud.clear();
    return;
  }
  pcl::fromPCLPointCloud2(blob, cloud);
}

}  // namespace pcl_greenseg::tools
