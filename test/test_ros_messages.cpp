#include <gtest/gtest.h>

#include <string>

#include "bag_test_writer.h"
#include "pcl_greenseg/io/ros_messages.h"

using bag_test::Bytes;
using pcl_greenseg::RosCameraInfo;
using pcl_greenseg::RosImage;

namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

RosCameraInfo cameraInfo() {
  RosCameraInfo info;
  info.header = {7, {360, 815089000}, "depth_optical"};
  info.height = 480;
  info.width = 640;
  info.distortion_model = "Inverse Brown Conrady";
  info.D = {0.1, -0.2, 0.001, 0.002, 0.03};
  info.K = {390.4, 0, 331.3, 0, 390.5, 242.1, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {390.4, 0, 331.3, 0, 0, 390.5, 242.1, 0, 0, 0, 1, 0};
  info.binning_x = 1;
  info.binning_y = 2;
  info.roi = {3, 4, 5, 6, true};
  return info;
}

RosImage image() {
  RosImage out;
  out.header = {169, {360, 815089000}, "0"};
  out.height = 2;
  out.width = 3;
  out.encoding = "mono16";
  out.step = 6;
  out.data = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  return out;
}

}  // namespace

TEST(RosMessages, CameraInfoRoundTrips) {
  const RosCameraInfo info = cameraInfo();
  const Bytes bytes = bag_test::serialize(info);
  RosCameraInfo got;
  std::string error;
  ASSERT_TRUE(pcl_greenseg::parseCameraInfo(bytes.data(), bytes.size(), got, error)) << error;
  EXPECT_EQ(got.header.seq, 7u);
  EXPECT_EQ(got.header.stamp, info.header.stamp);
  EXPECT_EQ(got.header.frame_id, "depth_optical");
  EXPECT_EQ(got.width, 640u);
  EXPECT_EQ(got.height, 480u);
  EXPECT_EQ(got.distortion_model, info.distortion_model);
  EXPECT_EQ(got.D, info.D);
  EXPECT_EQ(got.K, info.K);
  EXPECT_EQ(got.R, info.R);
  EXPECT_EQ(got.P, info.P);
  EXPECT_EQ(got.binning_x, 1u);
  EXPECT_EQ(got.binning_y, 2u);
  EXPECT_EQ(got.roi.x_offset, 3u);
  EXPECT_EQ(got.roi.width, 6u);
  EXPECT_TRUE(got.roi.do_rectify);
}

TEST(RosMessages, ImageFloatAndStringRoundTrip) {
  const Bytes bytes = bag_test::serialize(image());
  RosImage got;
  std::string error;
  ASSERT_TRUE(pcl_greenseg::parseImage(bytes.data(), bytes.size(), got, error)) << error;
  EXPECT_EQ(got.header.seq, 169u);
  EXPECT_EQ(got.encoding, "mono16");
  EXPECT_EQ(got.step, 6u);
  EXPECT_EQ(got.data, image().data);

  const Bytes f = bag_test::serializeFloat32(0.001f);
  float value = 0;
  ASSERT_TRUE(pcl_greenseg::parseFloat32(f.data(), f.size(), value, error)) << error;
  EXPECT_EQ(value, 0.001f);

  Bytes s;
  bag_test::putString(s, "Number of meters represented by a single depth unit");
  std::string text;
  ASSERT_TRUE(pcl_greenseg::parseString(s.data(), s.size(), text, error)) << error;
  EXPECT_EQ(text, "Number of meters represented by a single depth unit");
}

TEST(RosMessages, EveryTruncationAndTrailingBytesAreErrors) {
  const Bytes info = bag_test::serialize(cameraInfo());
  const Bytes img = bag_test::serialize(image());
  for (std::size_t size = 0; size < info.size(); ++size) {
    RosCameraInfo got;
    std::string error;
    EXPECT_FALSE(pcl_greenseg::parseCameraInfo(info.data(), size, got, error)) << size;
    EXPECT_TRUE(contains(error, "sensor_msgs/CameraInfo: field ")) << error;
  }
  for (std::size_t size = 0; size < img.size(); ++size) {
    RosImage got;
    std::string error;
    EXPECT_FALSE(pcl_greenseg::parseImage(img.data(), size, got, error)) << size;
    EXPECT_TRUE(contains(error, "sensor_msgs/Image: field ")) << error;
  }
  Bytes longer = img;
  longer.push_back(0);
  RosImage got;
  std::string error;
  EXPECT_FALSE(pcl_greenseg::parseImage(longer.data(), longer.size(), got, error));
  EXPECT_EQ(error, "sensor_msgs/Image: 1 bytes left after the last field");
  float value = 0;
  EXPECT_FALSE(pcl_greenseg::parseFloat32(longer.data(), 3, value, error));
  EXPECT_EQ(error, "std_msgs/Float32: field data runs past the end of the message");
}

TEST(RosMessages, HugeLengthFieldsAreErrorsNotAllocations) {
  // D claims 2^32 - 1 doubles (32 GiB): refused before any allocation.
  RosCameraInfo info = cameraInfo();
  info.D.clear();
  Bytes bytes = bag_test::serialize(info);
  const std::size_t d_count_at = 4 + 8 + 4 + 13 + 4 + 4 + 4 + info.distortion_model.size();
  ASSERT_EQ(bytes[d_count_at], 0u);
  for (int i = 0; i < 4; ++i) bytes[d_count_at + i] = 0xff;
  RosCameraInfo got;
  std::string error;
  EXPECT_FALSE(pcl_greenseg::parseCameraInfo(bytes.data(), bytes.size(), got, error));
  EXPECT_TRUE(contains(error, "field D claims 34359738360 bytes")) << error;
  EXPECT_TRUE(got.D.empty());

  // The image data and the encoding string claim 4 GiB.
  RosImage img = image();
  Bytes image_bytes = bag_test::serialize(img);
  const std::size_t data_len_at = image_bytes.size() - img.data.size() - 4;
  for (int i = 0; i < 4; ++i) image_bytes[data_len_at + i] = 0xff;
  RosImage got_image;
  EXPECT_FALSE(pcl_greenseg::parseImage(image_bytes.data(), image_bytes.size(), got_image, error));
  EXPECT_EQ(error, "sensor_msgs/Image: field data claims 4294967295 bytes, 12 left");
  const std::size_t encoding_len_at = 4 + 8 + 4 + 1 + 4 + 4;
  image_bytes = bag_test::serialize(img);
  for (int i = 0; i < 4; ++i) image_bytes[encoding_len_at + i] = 0xff;
  EXPECT_FALSE(pcl_greenseg::parseImage(image_bytes.data(), image_bytes.size(), got_image, error));
  EXPECT_TRUE(contains(error, "field encoding claims 4294967295 bytes")) << error;
}
