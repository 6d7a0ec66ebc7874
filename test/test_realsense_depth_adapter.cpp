#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <pcl/io/pcd_io.h>

#include "pcl_greenseg/io/depth_image_io.h"
#include "pcl_greenseg/io/intrinsics_io.h"
#include "pcl_greenseg/io/realsense_depth_adapter.h"

using pcl_greenseg::CameraIntrinsics;
using pcl_greenseg::ColorImage;
using pcl_greenseg::DepthImage;
using pcl_greenseg::DistortionModel;
using pcl_greenseg::RealSenseDepthAdapter;

namespace {

namespace fs = std::filesystem;

const std::string kData = PCL_GREENSEG_TEST_DATA_DIR;
const std::string kConfig = std::string(PCL_GREENSEG_TEST_DATA_DIR) + "/../config/";
const std::string kD435Depth = kData + "/realsense_d435/Depth_0_0_z16.png";

DepthImage loadDepth(const std::string& path) {
  DepthImage image;
  std::string error;
  EXPECT_TRUE(pcl_greenseg::loadDepthImage(path, image, error)) << error;
  return image;
}

CameraIntrinsics loadK(const std::string& path, std::uint32_t width = 0, std::uint32_t height = 0) {
  CameraIntrinsics k;
  std::string error;
  EXPECT_TRUE(pcl_greenseg::loadIntrinsics(path, width, height, k, error)) << error;
  return k;
}

/// Largest |x fx / z + cx - u| and |y fy / z + cy - v| over the valid samples of an
/// organized cloud made with pinhole intrinsics `k`; also counts the valid samples.
double reprojectionError(const pcl::PointCloud<pcl::PointXYZ>& cloud, const CameraIntrinsics& k,
                         std::size_t& valid) {
  double worst = 0.0;
  valid = 0;
  for (std::uint32_t v = 0; v < cloud.height; ++v) {
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      const pcl::PointXYZ& p = cloud.at(u, v);
      if (!std::isfinite(p.z)) continue;
      ++valid;
      worst = std::max(worst, std::abs(p.x * k.fx / p.z + k.cx - u));
      worst = std::max(worst, std::abs(p.y * k.fy / p.z + k.cy - v));
    }
  }
  return worst;
}

std::size_t nonZero(const DepthImage& image) {
  return static_cast<std::size_t>(
      std::count_if(image.data.begin(), image.data.end(), [](std::uint16_t d) { return d != 0; }));
}

}  // namespace

TEST(RealSenseDepthAdapter, ReproducesTheIntrinsicsOnEveryRealDepthImage) {
  struct Case {
    std::string depth, intrinsics;
  };
  const Case cases[] = {
      {kD435Depth, kConfig + "intrinsics_d435_640x480.json"},
      {kData + "/rgbd/tum_office_depth.png", kConfig + "intrinsics_tum_fr1.json"},
      {kData + "/rgbd/nyu_dining_rawdepth.png", kConfig + "intrinsics_nyu_crop.json"},
      {kData + "/rgbd/cape_tunnel_depth.png", kConfig + "intrinsics_cape_ir.json"},
      {kData + "/pcl_floor/tiff/frame_20121214T142255.814212_depth.tiff",
       kData + "/pcl_floor/tiff/intrinsics.xml"},
  };
  for (const Case& c : cases) {
    const DepthImage depth = loadDepth(c.depth);
    const CameraIntrinsics k = loadK(c.intrinsics, depth.width, depth.height);
    RealSenseDepthAdapter adapter(k);
    pcl::PointCloud<pcl::PointXYZ> cloud;
    std::string error;
    ASSERT_TRUE(adapter.convert(depth, cloud, error)) << error;
    EXPECT_EQ(cloud.width, depth.width);
    EXPECT_EQ(cloud.height, depth.height);
    EXPECT_FALSE(cloud.is_dense);  // every real frame has holes
    std::size_t valid = 0;
    const double worst = reprojectionError(cloud, k, valid);
    EXPECT_EQ(valid, nonZero(depth)) << c.depth;  // every depth, and only depth, is a point
    EXPECT_LT(worst, 1e-3) << c.depth;
    std::printf("%s: %zu points, largest reprojection error %.2e px\n",
                c.depth.substr(kData.size() + 1).c_str(), valid, worst);
    // z is the depth value times the scale, exactly as a float.
    for (std::size_t i = 0; i < depth.data.size(); ++i) {
      if (depth.data[i] == 0) continue;
      ASSERT_EQ(cloud[i].z, static_cast<float>(depth.data[i] * k.depth_scale)) << i;
    }
  }
}

TEST(RealSenseDepthAdapter, MatchesThePclFloorOrganizedPcds) {
  // PCL's floor frames as 16-bit TIFFs (mm) and as the organized clouds PCL shipped with them.
  const CameraIntrinsics k = loadK(kData + "/pcl_floor/tiff/intrinsics.xml", 640, 480);
  RealSenseDepthAdapter adapter(k);
  // The first frame is the demo's (data/pcl_floor), the two after it are in
  // data/pcl_floor/sequence.
  for (const char* frame : {"frame_20121214T142255.814212", "sequence/frame_20121214T142256.068683",
                            "sequence/frame_20121214T142256.332395"}) {
    const std::string name = fs::path(frame).filename().string();
    const DepthImage depth = loadDepth(kData + "/pcl_floor/tiff/" + name + "_depth.tiff");
    const std::string pcd = kData + "/pcl_floor/" + frame + ".pcd";
    pcl::PointCloud<pcl::PointXYZ> reference;
    ASSERT_EQ(pcl::io::loadPCDFile(pcd, reference), 0) << "cannot read " << pcd;
    ASSERT_EQ(reference.width, 640U);
    ASSERT_EQ(reference.height, 480U);
    pcl::PointCloud<pcl::PointXYZ> cloud;
    std::string error;
    ASSERT_TRUE(adapter.convert(depth, cloud, error)) << error;
    double worst = 0.0;
    std::size_t both = 0, only_one = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const bool ours = std::isfinite(cloud[i].z), theirs = std::isfinite(reference[i].z);
      if (ours != theirs) {
        ++only_one;
        continue;
      }
      if (!ours) continue;
      ++both;
      worst = std::max(
          worst,
          static_cast<double>(
              (cloud[i].getVector3fMap() - reference[i].getVector3fMap()).cwiseAbs().maxCoeff()));
    }
    std::printf("pcl_floor %s: %zu points in both, %zu in one only, largest difference %.3g m\n",
                frame, both, only_one, worst);
    EXPECT_EQ(only_one, 0U) << frame;
    EXPECT_GT(both, 640U * 480U / 2) << frame;
    // Measured 1.19e-7 m: one float rounding at 1-2 m (the PCDs were made with the same
    // fx = fy = 525, cx = 320, cy = 240 and 1 mm units).
    EXPECT_LT(worst, 2.5e-7) << frame;
  }
}

TEST(RealSenseDepthAdapter, StrideKeepsTheCloudOrganizedAndTheIntrinsicsConsistent) {
  const DepthImage depth = loadDepth(kD435Depth);
  const CameraIntrinsics k = loadK(kConfig + "intrinsics_d435_640x480.json");
  RealSenseDepthAdapter full(k), half(k);
  half.setStride(2);
  pcl::PointCloud<pcl::PointXYZ> full_cloud, half_cloud;
  std::string error;
  ASSERT_TRUE(full.convert(depth, full_cloud, error)) << error;
  ASSERT_TRUE(half.convert(depth, half_cloud, error)) << error;
  ASSERT_EQ(half_cloud.width, 320U);
  ASSERT_EQ(half_cloud.height, 240U);
  EXPECT_TRUE(half_cloud.isOrganized());

  const CameraIntrinsics d = half.decimatedIntrinsics();
  EXPECT_EQ(d.width, 320U);
  EXPECT_EQ(d.height, 240U);
  EXPECT_DOUBLE_EQ(d.fx, k.fx / 2);
  EXPECT_DOUBLE_EQ(d.fy, k.fy / 2);
  EXPECT_DOUBLE_EQ(d.cx, k.cx / 2);  // sample i sits at u = 2 i
  EXPECT_DOUBLE_EQ(d.cy, k.cy / 2);
  EXPECT_EQ(d.validate(), "");
  std::size_t valid = 0;
  EXPECT_LT(reprojectionError(half_cloud, d, valid), 1e-3);
  EXPECT_GT(valid, 0U);
  // Sample (i, j) is the full-resolution point of pixel (2 i, 2 j), bit for bit.
  for (std::uint32_t j = 0; j < 240; ++j) {
    for (std::uint32_t i = 0; i < 320; ++i) {
      const auto& a = half_cloud.at(i, j);
      const auto& b = full_cloud.at(2 * i, 2 * j);
      if (!std::isfinite(b.z)) {
        ASSERT_FALSE(std::isfinite(a.z));
        continue;
      }
      ASSERT_EQ(a.x, b.x);
      ASSERT_EQ(a.y, b.y);
      ASSERT_EQ(a.z, b.z);
    }
  }
  // Odd sizes: samples at 0, 3, ..., 639 -> 214 columns; 0, 3, ..., 477 -> 160 rows.
  half.setStride(3);
  ASSERT_TRUE(half.convert(depth, half_cloud, error)) << error;
  EXPECT_EQ(half_cloud.width, 214U);
  EXPECT_EQ(half_cloud.height, 160U);
  EXPECT_EQ(half.decimatedIntrinsics().width, 214U);
  EXPECT_LT(reprojectionError(half_cloud, half.decimatedIntrinsics(), valid), 1e-3);
}

TEST(RealSenseDepthAdapter, ReusesBuffersAndRays) {
  const DepthImage depth = loadDepth(kD435Depth);
  RealSenseDepthAdapter adapter(loadK(kConfig + "intrinsics_d435_640x480.json"));
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::string error;
  ASSERT_TRUE(adapter.convert(depth, cloud, error)) << error;
  const pcl::PointXYZ* buffer = cloud.points.data();
  EXPECT_EQ(adapter.rayTableBuilds(), 1U);
  ASSERT_TRUE(adapter.convert(depth, cloud, error)) << error;
  EXPECT_EQ(cloud.points.data(), buffer);  // no reallocation frame after frame
  adapter.setDepthScale(0.002);            // the rays do not depend on the scale
  ASSERT_TRUE(adapter.convert(depth, cloud, error)) << error;
  EXPECT_EQ(cloud.points.data(), buffer);
  EXPECT_EQ(adapter.rayTableBuilds(), 1U);
  adapter.setStride(2);
  ASSERT_TRUE(adapter.convert(depth, cloud, error)) << error;
  EXPECT_EQ(adapter.rayTableBuilds(), 2U);
}

TEST(RealSenseDepthAdapter, DepthScaleRangeAndExtrinsics) {
  const DepthImage depth = loadDepth(kD435Depth);
  const CameraIntrinsics k = loadK(kConfig + "intrinsics_d435_640x480.json");
  RealSenseDepthAdapter adapter(k);
  pcl::PointCloud<pcl::PointXYZ> optical, cloud;
  std::string error;
  ASSERT_TRUE(adapter.convert(depth, optical, error)) << error;
  EXPECT_TRUE(optical.sensor_origin_.head<3>().isZero());
  EXPECT_TRUE(optical.sensor_orientation_.isApprox(Eigen::Quaternionf::Identity()));

  // Depth scale override: every point twice as far.
  adapter.setDepthScale(0.002);
  EXPECT_EQ(adapter.getDepthScale(), 0.002);
  ASSERT_TRUE(adapter.convert(depth, cloud, error)) << error;
  for (std::size_t i = 0; i < cloud.size(); i += 97) {
    if (std::isfinite(optical[i].z)) {
      EXPECT_FLOAT_EQ(cloud[i].z, 2 * optical[i].z);
    }
  }
  adapter.setDepthScale(0.0);
  EXPECT_EQ(adapter.getDepthScale(), k.depth_scale);

  // The Table 2 range filter on the camera depth.
  adapter.setDepthRange(0.5, 1.5);
  ASSERT_TRUE(adapter.convert(depth, cloud, error)) << error;
  std::size_t kept = 0, expected = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const double z = depth.data[i] * k.depth_scale;
    if (depth.data[i] != 0 && z >= 0.5 && z <= 1.5) ++expected;
    if (std::isfinite(cloud[i].z)) {
      ++kept;
      EXPECT_GE(cloud[i].z, 0.5F);
      EXPECT_LE(cloud[i].z, 1.5F);
    }
  }
  EXPECT_EQ(kept, expected);
  EXPECT_GT(kept, 0U);
  EXPECT_LT(kept, nonZero(depth));
  adapter.clearDepthRange();

  // Extrinsics: the mOSD nominal mount (0.59 m up, 38.5 degrees down), Eq. 1 per point.
  Eigen::Isometry3f mount = Eigen::Isometry3f::Identity();
  mount.linear() << 0, -0.622515F, 0.782608F, -1, 0, 0, 0, -0.782608F, -0.622515F;
  mount.translation() = Eigen::Vector3f(0.1F, 0.0F, 0.59F);
  adapter.setExtrinsics(mount);
  ASSERT_TRUE(adapter.convert(depth, cloud, error)) << error;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!std::isfinite(optical[i].z)) {
      ASSERT_FALSE(std::isfinite(cloud[i].z));
      continue;
    }
    ASSERT_TRUE(cloud[i].getVector3fMap().isApprox(mount * optical[i].getVector3fMap(), 1e-6F));
  }
  EXPECT_TRUE(cloud.sensor_origin_.head<3>().isApprox(mount.translation()));
  EXPECT_TRUE(cloud.sensor_orientation_.toRotationMatrix().isApprox(mount.linear(), 1e-5F));
}

TEST(RealSenseDepthAdapter, DistortionFollowsTheRays) {
  // A pinhole with a distortion model: every point is depth * scale * ray(u, v).
  const DepthImage depth = loadDepth(kD435Depth);
  CameraIntrinsics k = loadK(kConfig + "intrinsics_d435_640x480.json");
  k.model = DistortionModel::kInverseBrownConrady;
  k.coeffs = {-0.055, 0.065, -0.0007, 0.0006, -0.021};
  RealSenseDepthAdapter adapter(k);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::string error;
  ASSERT_TRUE(adapter.convert(depth, cloud, error)) << error;
  for (std::uint32_t v = 0; v < 480; v += 7) {
    for (std::uint32_t u = 0; u < 640; u += 5) {
      const std::uint16_t d = depth.data[v * 640 + u];
      if (d == 0) continue;
      const Eigen::Vector3f expected = k.ray(u, v) * static_cast<float>(d * k.depth_scale);
      ASSERT_TRUE(cloud.at(u, v).getVector3fMap().isApprox(expected, 1e-6F)) << u << " " << v;
    }
  }
}

TEST(RealSenseDepthAdapter, ColourOfTheSamePixel) {
  const DepthImage depth = loadDepth(kD435Depth);
  ColorImage color;
  std::string error;
  ASSERT_TRUE(
      pcl_greenseg::loadColorImage(kData + "/realsense_d435/Color_0_0_rgb.png", color, error))
      << error;
  RealSenseDepthAdapter adapter(loadK(kConfig + "intrinsics_d435_640x480.json"));
  adapter.setStride(2);
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  ASSERT_TRUE(adapter.convert(depth, color, cloud, error)) << error;
  ASSERT_EQ(cloud.width, 320U);
  for (std::uint32_t j = 0; j < 240; j += 3) {
    for (std::uint32_t i = 0; i < 320; i += 3) {
      const std::size_t pixel = (2 * j) * 640 + 2 * i;
      ASSERT_EQ(cloud.at(i, j).r, color.rgb[3 * pixel]);
      ASSERT_EQ(cloud.at(i, j).g, color.rgb[3 * pixel + 1]);
      ASSERT_EQ(cloud.at(i, j).b, color.rgb[3 * pixel + 2]);
    }
  }
  ColorImage small = color;
  small.width = 320;
  EXPECT_FALSE(adapter.convert(depth, small, cloud, error));
  EXPECT_NE(error.find("does not match the depth image"), std::string::npos) << error;
}

TEST(RealSenseDepthAdapter, RefusesInconsistentInput) {
  DepthImage depth = loadDepth(kD435Depth);
  const CameraIntrinsics k = loadK(kConfig + "intrinsics_d435_640x480.json");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.resize(3);
  std::string error;
  const auto refused = [&cloud, &error](RealSenseDepthAdapter& adapter, const DepthImage& image,
                                        const std::string& part) {
    error.clear();
    EXPECT_FALSE(adapter.convert(image, cloud, error));
    EXPECT_NE(error.find(part), std::string::npos) << "'" << part << "' not in: " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    EXPECT_EQ(cloud.size(), 3U);  // untouched
  };
  {
    CameraIntrinsics other = k;
    other.width = 848;
    RealSenseDepthAdapter adapter(other);
    refused(adapter, depth, "depth image 640x480 does not match the 848x480 of the intrinsics");
  }
  {
    CameraIntrinsics bad = k;
    bad.fx = 0.0;
    RealSenseDepthAdapter adapter(bad);
    refused(adapter, depth, "invalid intrinsics: focal lengths");
  }
  {
    RealSenseDepthAdapter adapter(k);
    adapter.setStride(0);
    refused(adapter, depth, "stride 0 must be at least 1");
  }
  {
    RealSenseDepthAdapter adapter(k);
    adapter.setDepthScale(-1.0);
    refused(adapter, depth, "depth scale -1");
  }
  {
    RealSenseDepthAdapter adapter(k);
    adapter.setDepthRange(2.0, 1.0);
    refused(adapter, depth, "depth range [2, 1]");
  }
  {
    RealSenseDepthAdapter adapter(k);
    DepthImage short_data = depth;
    short_data.data.resize(100);
    refused(adapter, short_data, "holds 100 values");
  }
}
