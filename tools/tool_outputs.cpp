#include "tool_outputs.h"

#include <filesystem>

#include <pcl/conversions.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/common/point_types.h"
#include "pcl_greenseg/io/pcd_io.h"

namespace pcl_greenseg::tools {

template <typename PointT>
bool saveCloud(const std::string& path, const pcl::PointCloud<PointT>& cloud, std::string& error,
               PCDEncoding encoding) {
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  return savePCDAtomic(path, blob, cloud.sensor_origin_, cloud.sensor_orientation_, error,
                       encoding);
}

template bool saveCloud<PointGreenSeg>(const std::string&, const pcl::PointCloud<PointGreenSeg>&,
                                       std::string&, PCDEncoding);
template bool saveCloud<pcl::PointXYZ>(const std::string&, const pcl::PointCloud<pcl::PointXYZ>&,
                                       std::string&, PCDEncoding);
template bool saveCloud<pcl::PointXYZRGB>(const std::string&,
                                          const pcl::PointCloud<pcl::PointXYZRGB>&, std::string&,
                                          PCDEncoding);
template bool saveCloud<pcl::PointXYZL>(const std::string&, const pcl::PointCloud<pcl::PointXYZL>&,
                                        std::string&, PCDEncoding);

std::string baseName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

std::string joinPath(const std::string& folder, const std::string& name) {
  return (std::filesystem::path(folder) / name).string();
}

bool ensureFolder(const std::string& folder, std::string& error) {
  std::error_code code;
  std::filesystem::create_directories(folder, code);
  if (code || !std::filesystem::is_directory(folder, code)) {
    error = folder + ": cannot create the output folder";
    return false;
  }
  return true;
}

}  // namespace pcl_greenseg::tools
