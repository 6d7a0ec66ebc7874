#pragma once

// Writing a tool's outputs: whole files only (through a temporary), folders and names.

#include <string>

#include <pcl/point_cloud.h>

#include "pcl_greenseg/io/pcd_io.h"

namespace pcl_greenseg::tools {

/// Writes any registered point type as PCD (binary-compressed unless told otherwise),
/// through a temporary file.
template <typename PointT>
bool saveCloud(const std::string& path, const pcl::PointCloud<PointT>& cloud, std::string& error,
               PCDEncoding encoding = PCDEncoding::kBinaryCompressed);

/// The file name without its folder.
std::string baseName(const std::string& path);

/// Joins folder and file name.
std::string joinPath(const std::string& folder, const std::string& name);

/// Creates the folder (and parents) if missing.
bool ensureFolder(const std::string& folder, std::string& error);

}  // namespace pcl_greenseg::tools
