#pragma once

#include <string>

#include <pcl/PCLPointCloud2.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Geometry>

namespace pcl_greenseg {

/// A PCD file as read from disk: every field of the file, plus its VIEWPOINT.
struct PCDCloud {
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f sensor_origin = Eigen::Vector4f::Zero();
  Eigen::Quaternionf sensor_orientation = Eigen::Quaternionf::Identity();
};

/// Loads a PCD file without inheriting PCL's reader crashes and hangs on hostile input:
/// the path must be a regular readable file, the header is parsed and checked first
/// (known DATA kind, consistent FIELDS/SIZE/TYPE/COUNT, WIDTH * HEIGHT == POINTS,
/// the data section can really hold POINTS points), and only then is PCL's reader used.
/// Returns false with a one-line `error` (naming the file) on any problem.
bool loadPCD(const std::string& path, PCDCloud& cloud, std::string& error);

/// Extracts x y z (the fields must exist, float32) into a PointXYZL cloud, keeping width,
/// height and is_dense. The input's own `label` field is never copied: labels start at 0.
bool toXYZL(const pcl::PCLPointCloud2& blob, pcl::PointCloud<pcl::PointXYZL>& cloud,
            std::string& error);

/// The DATA kind of a written PCD file.
enum class PCDEncoding {
  /// PCL's LZF-compressed columns: 26-44 % of the raw size on labelled frames, but the
  /// compression costs more than GreenSeg itself on a decimated frame.
  kBinaryCompressed,
  /// The points as they lie in memory: written at the speed of a copy.
  kBinary,
};

/// "binary_compressed" or "binary", as in a PCD header's DATA line.
const char* encodingName(PCDEncoding encoding);
/// The inverse of encodingName; false for any other text.
bool parseEncoding(const std::string& name, PCDEncoding& encoding);

/// Writes `blob` as PCD (binary-compressed unless told otherwise) through a temporary file in
/// the same folder, then renames it over `path`: a failed or interrupted write never leaves
/// a partial file.
bool savePCDAtomic(const std::string& path, const pcl::PCLPointCloud2& blob,
                   const Eigen::Vector4f& sensor_origin,
                   const Eigen::Quaternionf& sensor_orientation, std::string& error,
                   PCDEncoding encoding = PCDEncoding::kBinaryCompressed);

/// Writes `text` to `path` through a temporary file and rename.
bool writeTextFileAtomic(const std::string& path, const std::string& text, std::string& error);

/// Reads a whole (configuration-sized, at most 64 MiB) regular file; an empty file gives an
/// empty `text`. Returns false with a one-line `error` naming the file.
bool readTextFile(const std::string& path, std::string& text, std::string& error);

}  // namespace pcl_greenseg
