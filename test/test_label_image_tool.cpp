// pcl_greenseg_label_image: label colours in the sensor's view and from above (-top_view).

#include <pcl/io/pcd_io.h>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/io/depth_image_io.h"
#include "tool_test_support.h"

namespace pcl_greenseg::test {
namespace {

class LabelImageTool : public ToolTest {
 protected:
  /// An organized 2 x 2 cloud: (x, y, z, label) per pixel, row-major.
  std::string writeCloud(const std::string& name, const std::vector<pcl::PointXYZL>& points) {
    pcl::PointCloud<pcl::PointXYZL> cloud;
    for (const auto& p : points) cloud.push_back(p);
    cloud.width = 2;  // after push_back, which makes the cloud one row
    cloud.height = 2;
    cloud.is_dense = false;
    EXPECT_EQ(pcl::io::savePCDFileBinary(path(name), cloud), 0);
    return path(name);
  }

  ColorImage readPng(const std::string& name) {
    ColorImage image;
    std::string error;
    EXPECT_TRUE(loadColorImage(path(name), image, error)) << error;
    return image;
  }
};

pcl::PointXYZL point(float x, float y, float z, Label label) {
  pcl::PointXYZL p;
  p.x = x;
  p.y = y;
  p.z = z;
  p.label = toValue(label);
  return p;
}

bool hasColour(const ColorImage& image, std::uint32_t u, std::uint32_t v, Label label) {
  const LabelColor c = labelColor(label);
  const std::uint8_t* p = &image.rgb[(static_cast<std::size_t>(v) * image.width + u) * 3];
  return p[0] == c.r && p[1] == c.g && p[2] == c.b;
}

// Ground at (1.0, 0.5), obstacle at (1.0, -0.5), above over the obstacle at (1.0, -0.5, 0.8),
// noise at (0.0, 0.0) just outside the view's lower edge.
const std::vector<pcl::PointXYZL> kPoints = {
    point(1.0F, 0.5F, 0.0F, Label::kGround), point(1.0F, -0.5F, 0.2F, Label::kObstacle),
    point(1.0F, -0.5F, 0.8F, Label::kAbove), point(-0.01F, 0.0F, 0.0F, Label::kNoise)};

TEST_F(LabelImageTool, SensorViewColoursEveryPixel) {
  const std::string cloud = writeCloud("a.pcd", kPoints);
  const ToolRun r = run("pcl_greenseg_label_image", {cloud, cloud, path("view.png")});
  ASSERT_EQ(r.status, 0) << r.err;
  const ColorImage image = readPng("view.png");
  ASSERT_EQ(image.width, 2U + 8U + 2U);  // two panels and the gap
  ASSERT_EQ(image.height, 2U);
  for (const std::uint32_t offset : {0U, 10U}) {
    EXPECT_TRUE(hasColour(image, offset + 0, 0, Label::kGround));
    EXPECT_TRUE(hasColour(image, offset + 1, 0, Label::kObstacle));
    EXPECT_TRUE(hasColour(image, offset + 0, 1, Label::kAbove));
    EXPECT_TRUE(hasColour(image, offset + 1, 1, Label::kNoise));
  }
}

TEST_F(LabelImageTool, TopViewShowsTheHighestPointOfEachCell) {
  const std::string cloud = writeCloud("a.pcd", kPoints);
  // x in [0, 2] up the image, y in [-1, 1] right to left, 0.5 m per pixel: 4 x 4 pixels.
  const ToolRun r =
      run("pcl_greenseg_label_image", {cloud, path("top.png"), "-top_view", "0,2,-1,1,0.5"});
  ASSERT_EQ(r.status, 0) << r.err;
  const ColorImage image = readPng("top.png");
  ASSERT_EQ(image.width, 4U);
  ASSERT_EQ(image.height, 4U);
  // x = 1.0 -> row (2 - 1) / 0.5 = 2; y = 0.5 -> column (1 - 0.5) / 0.5 = 1; y = -0.5 -> 3.
  EXPECT_TRUE(hasColour(image, 1, 2, Label::kGround));
  EXPECT_TRUE(hasColour(image, 3, 2, Label::kAbove));  // the overhang hides the obstacle
  std::size_t unknown = 0;
  for (std::uint32_t v = 0; v < 4; ++v)
    for (std::uint32_t u = 0; u < 4; ++u) unknown += hasColour(image, u, v, Label::kUnknown);
  EXPECT_EQ(unknown, 14U);  // the noise point at x = -0.01 lies outside the rectangle
}

TEST_F(LabelImageTool, BadTopViewIsOneLine) {
  const std::string cloud = writeCloud("a.pcd", kPoints);
  for (const char* spec :
       {"0,2,-1,1", "2,0,-1,1,0.5", "0,2,-1,1,0", "0,2,-1,1,0.5x", "0,1000,-1,1,0.0001"}) {
    const ToolRun r = run("pcl_greenseg_label_image", {cloud, path("top.png"), "-top_view", spec});
    EXPECT_TRUE(failedWithOneErrorLine(r)) << spec;
    EXPECT_FALSE(fs::exists(path("top.png"))) << spec;
  }
}

}  // namespace
}  // namespace pcl_greenseg::test
