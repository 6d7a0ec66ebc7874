#include "pcl_greenseg/sim/simulation_writer.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <fstream>

#include <pcl/io/lzf.h>
#include <unistd.h>

#include "pcl_greenseg/io/intrinsics_io.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "pcl_greenseg/sim/scene_io.h"

namespace pcl_greenseg::sim {

namespace {

const char* const kTumHeader = "# timestamp tx ty tz qx qy qz qw\n";

std::string join(const std::string& folder, const std::string& name) {
  return (std::filesystem::path(folder) / name).string();
}

}  // namespace

std::string SimulationWriter::frameName(std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%06zu.pcd", index);
  return name;
}

std::string SimulationWriter::tumLine(double timestamp, const Eigen::Isometry3d& pose) {
  Eigen::Quaterniond q(pose.linear());
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one of the two equal quaternions, always
  const Eigen::Vector3d t = pose.translation();
  char line[256];
  std::snprintf(line, sizeof(line), "%.6f %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", timestamp, t.x(),
                t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
  return line;
}

bool SimulationWriter::open(const std::string& folder, const SceneDescription& scene,
                            const CameraIntrinsics& intrinsics, const Extrinsics& mount,
                            std::string& error) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec || !std::filesystem::is_directory(folder)) {
    error = folder + ": cannot create the output folder" + (ec ? ": " + ec.message() : "");
    return false;
  }
  folder_ = folder;
  camera_lines_ = base_lines_ = kTumHeader;
  return saveIntrinsicsJson(join(folder, "intrinsics.json"), intrinsics, error) &&
         saveExtrinsicsFile(join(folder, "extrinsics.yaml"), mount, error) &&
         saveScene(join(folder, "scene.yaml"), scene, error);
}

bool SimulationWriter::writeFrame(std::size_t index, double timestamp,
                                  const pcl::PointCloud<pcl::PointXYZL>& cloud,
                                  const Eigen::Isometry3d& camera_pose,
                                  const Eigen::Isometry3d& base_pose, std::string& error) {
  // PCL's binary_compressed layout, encoded here with reused buffers: through
  // savePCDAtomic (a std::ostringstream) and pcl::PCDWriter a frame took 2-3 times longer,
  // most of it allocating and copying 6.5 MB per frame.
  const std::size_t n = cloud.size();
  const std::size_t bytes = n * 16;
  soa_.resize(bytes);
  // memcpy, not a float* into the char buffer: no float object lives there (strict aliasing).
  char* out = soa_.data();
  for (std::size_t i = 0; i < n; ++i) {  // fields one after the other, as PCL compresses them
    std::memcpy(out + 4 * i, &cloud[i].x, 4);
    std::memcpy(out + 4 * (n + i), &cloud[i].y, 4);
    std::memcpy(out + 4 * (2 * n + i), &cloud[i].z, 4);
    std::memcpy(out + 4 * (3 * n + i), &cloud[i].label, 4);
  }
  compressed_.resize(bytes + bytes / 16 + 64);
  const unsigned int size =
      pcl::lzfCompress(soa_.data(), static_cast<unsigned int>(bytes), compressed_.data(),
                       static_cast<unsigned int>(compressed_.size()));
  const std::string path = join(folder_, frameName(index));
  if (size == 0 && bytes > 0) {
    error = path + ": cannot compress the frame";
    return false;
  }
  std::string header =
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z label\n"
      "SIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH " +
      std::to_string(cloud.width) + "\nHEIGHT " + std::to_string(cloud.height) +
      "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(n) + "\nDATA binary_compressed\n";
  const std::uint32_t sizes[2] = {size, static_cast<std::uint32_t>(bytes)};
  const std::string temporary = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    out.write(reinterpret_cast<const char*>(sizes), sizeof(sizes));
    out.write(reinterpret_cast<const char*>(compressed_.data()), size);
    out.close();
    if (!out) {
      std::remove(temporary.c_str());
      error = path + ": cannot write the frame";
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::remove(temporary.c_str());
    error = path + ": cannot write the frame: " + ec.message();
    return false;
  }
  camera_lines_ += tumLine(timestamp, camera_pose);
  base_lines_ += tumLine(timestamp, base_pose);
  return true;
}

bool SimulationWriter::finish(std::string& error) {
  return writeTextFileAtomic(join(folder_, "trajectory.txt"), camera_lines_, error) &&
         writeTextFileAtomic(join(folder_, "base_trajectory.txt"), base_lines_, error);
}

}  // namespace pcl_greenseg::sim
