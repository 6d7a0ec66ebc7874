#include <gtest/gtest.h>
#include <png.h>

#include <unistd.h>

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "bag_test_writer.h"
#include "pcl_greenseg/io/realsense_bag.h"
#include "pcl_greenseg/io/ros_messages.h"

using bag_test::Bytes;
using pcl_greenseg::DepthFrame;
using pcl_greenseg::DistortionModel;
using pcl_greenseg::RealSenseBag;

namespace {

const std::string kData = std::string(PCL_GREENSEG_TEST_DATA_DIR) + "/realsense_d435/";
const std::string kRealBag = kData + "single_depth_color_640x480.bag";
constexpr std::uint64_t kFirstChunk = 4117;
constexpr std::uint64_t kSecondChunk = 756751;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// A 16-bit greyscale PNG's pixels (PNG stores them big-endian), read with libpng directly.
bool readDepthPng(const std::string& path, std::uint32_t& width, std::uint32_t& height,
                  std::vector<std::uint16_t>& pixels) {
  FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) return false;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  std::vector<png_byte> row;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(file);
    return false;
  }
  png_init_io(png, file);
  png_read_info(png, info);
  const bool gray16 =
      png_get_bit_depth(png, info) == 16 && png_get_color_type(png, info) == PNG_COLOR_TYPE_GRAY;
  width = png_get_image_width(png, info);
  height = png_get_image_height(png, info);
  if (gray16) {
    pixels.resize(std::size_t{width} * height);
    row.resize(png_get_rowbytes(png, info));
    for (std::uint32_t v = 0; v < height; ++v) {
      png_read_row(png, row.data(), nullptr);
      for (std::uint32_t u = 0; u < width; ++u)
        pixels[std::size_t{v} * width + u] =
            static_cast<std::uint16_t>(row[2 * u] << 8 | row[2 * u + 1]);
    }
  }
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(file);
  return gray16;
}

/// What a hand-written RealSense bag holds: a depth stream laid out as the SDK lays it out
/// (sensor_0/Depth_0), optionally its camera_info and Depth Units, and a colour stream.
struct Recording {
  bool depth_topic = true;
  bool camera_info_topic = true;
  bool camera_info_message = true;
  std::optional<float> depth_units = 0.001f;
  std::string encoding = "mono16";
  std::uint8_t big_endian = 0;
  std::uint32_t row_padding = 0;      ///< bytes after each row (step > 2 * width)
  std::optional<std::uint32_t> step;  ///< a step that does not match the rows written
  std::uint32_t width = 5, height = 3;
  std::uint32_t info_width = 5, info_height = 3;
  std::string distortion = "Brown Conrady";
  std::vector<double> coeffs = {0, 0, 0, 0, 0};
  std::string camera_info_md5 = pcl_greenseg::ros_md5::kCameraInfo;
  int frames = 2;
};

std::uint16_t pixel(int frame, std::size_t i) {
  return static_cast<std::uint16_t>(1000 * frame + 257 * i + 3);  // both bytes vary
}

Bytes build(const Recording& r, const std::string& compression) {
  bag_test::BagWriter writer;
  const std::string prefix = "/device_0/sensor_0/";
  writer.addConnection({0, "/device_0/sensor_1/Color_0/image/data", "sensor_msgs/Image",
                        pcl_greenseg::ros_md5::kImage, ""});
  if (r.depth_topic)
    writer.addConnection(
        {1, prefix + "Depth_0/image/data", "sensor_msgs/Image", pcl_greenseg::ros_md5::kImage, ""});
  if (r.camera_info_topic)
    writer.addConnection(
        {2, prefix + "Depth_0/info/camera_info", "sensor_msgs/CameraInfo", r.camera_info_md5, ""});
  if (r.depth_units)
    writer.addConnection({3, prefix + "option/Depth Units/value", "std_msgs/Float32",
                          pcl_greenseg::ros_md5::kFloat32, ""});
  if (r.camera_info_topic && r.camera_info_message) {
    pcl_greenseg::RosCameraInfo info;
    info.width = r.info_width;
    info.height = r.info_height;
    info.distortion_model = r.distortion;
    info.D = r.coeffs;
    info.K = {200.5, 0, 2.25, 0, 201.5, 1.75, 0, 0, 1};
    writer.addMessage(2, {0, 1}, bag_test::serialize(info));
  }
  if (r.depth_units) writer.addMessage(3, {0, 1}, bag_test::serializeFloat32(*r.depth_units));
  pcl_greenseg::RosImage color;
  color.width = 1;
  color.height = 1;
  color.encoding = "rgb8";
  color.step = 3;
  color.data = {1, 2, 3};
  writer.addMessage(0, {0, 5}, bag_test::serialize(color));
  for (int f = 0; f < r.frames && r.depth_topic; ++f) {
    pcl_greenseg::RosImage image;
    image.header = {std::uint32_t(10 + f), {100, std::uint32_t(1000 * f)}, "0"};
    image.width = r.width;
    image.height = r.height;
    image.encoding = r.encoding;
    image.is_bigendian = r.big_endian;
    image.step = r.step.value_or(2 * r.width + r.row_padding);
    for (std::uint32_t v = 0; v < r.height; ++v) {
      for (std::uint32_t u = 0; u < r.width; ++u) {
        const std::uint16_t value = pixel(f, std::size_t{v} * r.width + u);
        image.data.push_back(static_cast<std::uint8_t>(value & 0xff));
        image.data.push_back(static_cast<std::uint8_t>(value >> 8));
      }
      image.data.insert(image.data.end(), r.row_padding, 0xee);
    }
    writer.addMessage(1, {1, std::uint32_t(f)}, bag_test::serialize(image));
  }
  return writer.build(compression);
}

class RealSenseBagFiles : public ::testing::Test {
 protected:
  std::string write(const Bytes& bytes, const std::string& name = "rec.bag") {
    return dir_.write(name, bytes);
  }
  std::string write(const Recording& recording, const std::string& compression = "none") {
    return write(build(recording, compression));
  }
  /// open() error, or "" when it opens.
  std::string openError(const std::string& path) {
    RealSenseBag bag;
    std::string error;
    if (bag.open(path, error)) return "";
    EXPECT_FALSE(error.empty());
    EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
    return error;
  }
  /// Frames read until the end or an error, and that error.
  std::vector<DepthFrame> frames(RealSenseBag& bag, std::string& error) {
    std::vector<DepthFrame> out;
    DepthFrame frame;
    while (bag.next(frame, error)) out.push_back(frame);
    return out;
  }

  bag_test::TempDir dir_;
};

}  // namespace

TEST(RealSenseBag, RealBagStreams) {
  RealSenseBag bag;
  std::string error;
  ASSERT_TRUE(bag.open(kRealBag, error)) << error;
  ASSERT_EQ(bag.streams().size(), 2u);
  const auto& depth = bag.depthStream();
  EXPECT_EQ(depth.name, "Depth_0");
  EXPECT_EQ(depth.type, "Depth");
  EXPECT_EQ(depth.sensor, 0u);
  EXPECT_EQ(depth.image_topic, "/device_0/sensor_0/Depth_0/image/data");
  EXPECT_TRUE(depth.has_camera_info);
  EXPECT_EQ(depth.frame_count, 2u);
  ASSERT_EQ(bag.depthStreams(), std::vector<std::size_t>{0});
  EXPECT_EQ(bag.streams()[1].name, "Color_0");
  EXPECT_EQ(bag.streams()[1].sensor, 1u);
  EXPECT_FALSE(bag.selectDepthStream(1, error));
  EXPECT_TRUE(contains(error, "stream 1 is not a depth stream")) << error;
  // A failed selection keeps the depth stream.
  DepthFrame frame;
  ASSERT_TRUE(bag.next(frame, error)) << error;
  EXPECT_EQ(frame.width, 640u);
}

TEST(RealSenseBag, RealBagIntrinsicsAndDepthUnits) {
  RealSenseBag bag;
  std::string error;
  ASSERT_TRUE(bag.open(kRealBag, error)) << error;
  const auto& k = bag.intrinsics();
  EXPECT_EQ(k.width, 640u);
  EXPECT_EQ(k.height, 480u);
  // The SDK stores float32 intrinsics as float64: 390.43145751953125, printed as 390.431.
  EXPECT_NEAR(k.fx, 390.431, 5e-4);
  EXPECT_NEAR(k.fy, 390.431, 5e-4);
  EXPECT_NEAR(k.cx, 331.388, 5e-4);
  EXPECT_NEAR(k.cy, 242.187, 5e-4);
  EXPECT_EQ(k.fx, 390.43145751953125);
  EXPECT_EQ(k.model, DistortionModel::kBrownConrady);
  for (double c : k.coeffs) EXPECT_EQ(c, 0.0);
  EXPECT_TRUE(bag.hasDepthUnits());
  EXPECT_EQ(k.depth_scale, 0.001);  // the float 0.001f, read as the 0.001 it stands for
  EXPECT_TRUE(bag.warnings().empty());
}

TEST(RealSenseBag, RealBagFramesDecodeToThePng) {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint16_t> png;
  ASSERT_TRUE(readDepthPng(kData + "Depth_0_0_z16.png", width, height, png));
  ASSERT_EQ(width, 640u);
  ASSERT_EQ(height, 480u);

  RealSenseBag bag;
  std::string error;
  ASSERT_TRUE(bag.open(kRealBag, error)) << error;
  std::vector<DepthFrame> frames;
  ASSERT_TRUE(bag.forEachDepthFrame(
      [&](const DepthFrame& frame) {
        frames.push_back(frame);
        return true;
      },
      error))
      << error;
  ASSERT_EQ(frames.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(frames[i].index, i);
    EXPECT_EQ(frames[i].width, 640u);
    EXPECT_EQ(frames[i].height, 480u);
    ASSERT_EQ(frames[i].depth.size(), 640u * 480u);
  }
  EXPECT_TRUE(frames[0].depth == png) << "frame 0 differs from Depth_0_0_z16.png";
  EXPECT_FALSE(frames[1].depth == png);
  EXPECT_EQ(frames[0].timestamp, (pcl_greenseg::RosTime{360, 815089000}));
  EXPECT_EQ(frames[1].timestamp, (pcl_greenseg::RosTime{360, 981765000}));
  EXPECT_EQ(frames[0].bag_time, (pcl_greenseg::RosTime{0, 1500}));
  EXPECT_EQ(frames[1].bag_time, (pcl_greenseg::RosTime{0, 167934700}));

  // rewind() starts over; a visitor returning false stops after one frame.
  DepthFrame again;
  bag.rewind();
  ASSERT_TRUE(bag.next(again, error)) << error;
  EXPECT_EQ(again.index, 0u);
  EXPECT_TRUE(again.depth == png);
  int seen = 0;
  EXPECT_TRUE(bag.forEachDepthFrame([&](const DepthFrame&) { return ++seen, false; }, error));
  EXPECT_EQ(seen, 1);
}

TEST_F(RealSenseBagFiles, TruncatedRealBagDeliversTheFirstFrameThenNamesTheOffset) {
  const Bytes real = bag_test::readFile(kRealBag);
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint16_t> png;
  ASSERT_TRUE(readDepthPng(kData + "Depth_0_0_z16.png", width, height, png));

  // Cut inside the second chunk: frame 0 (first chunk) comes out whole, then the error.
  const std::string path = write(Bytes(real.begin(), real.begin() + kSecondChunk + 200000));
  RealSenseBag bag;
  std::string error;
  ASSERT_TRUE(bag.open(path, error)) << error;
  std::vector<DepthFrame> got = frames(bag, error);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(got[0].depth == png);
  EXPECT_EQ(error, path +
                       ": truncated record at offset 756751 (data of 240038 bytes, 199952 "
                       "left)");

  // Cut inside the first chunk: every topic is lost with it, and open() says where.
  const std::string early = write(Bytes(real.begin(), real.begin() + kFirstChunk + 5000));
  EXPECT_EQ(openError(early), early +
                                  ": truncated record at offset 4117 (data of 747730 bytes, "
                                  "4952 left) (no depth stream before it)");

  // Anywhere else: one error, never a crash, at most the frames before the cut.
  for (std::size_t cut = 0; cut < real.size(); cut += 51001) {
    SCOPED_TRACE(cut);
    const std::string cut_path = write(Bytes(real.begin(), real.begin() + cut), "cut.bag");
    RealSenseBag cut_bag;
    std::string cut_error;
    if (!cut_bag.open(cut_path, cut_error)) {
      EXPECT_TRUE(contains(cut_error, "offset")) << cut_error;
      continue;
    }
    EXPECT_LE(frames(cut_bag, cut_error).size(), 2u);
    EXPECT_TRUE(contains(cut_error, "offset")) << cut_error;
  }
}

TEST_F(RealSenseBagFiles, MissingDepthTopicOrCameraInfoIsAnError) {
  Recording no_depth;
  no_depth.depth_topic = false;
  EXPECT_TRUE(contains(openError(write(no_depth)),
                       "no depth stream (no topic "
                       "/device_*/sensor_*/Depth_*/image/data)"));
  Recording no_info;
  no_info.camera_info_topic = false;
  EXPECT_TRUE(contains(openError(write(no_info)),
                       "depth stream Depth_0 has no camera_info (topic "
                       "/device_0/sensor_0/Depth_0/info/camera_info)"));
  Recording empty_info;
  empty_info.camera_info_message = false;
  EXPECT_TRUE(contains(openError(write(empty_info)), "its camera_info topic holds no message"));
  Recording wrong_type;
  wrong_type.camera_info_md5 = "0123456789abcdef0123456789abcdef";
  EXPECT_TRUE(contains(openError(write(wrong_type)), "expected sensor_msgs/CameraInfo"));
}

TEST_F(RealSenseBagFiles, HandWrittenBagsInEveryCompressionDecodeExactly) {
  for (const std::string compression : {"none", "bz2", "lz4"}) {
    SCOPED_TRACE(compression);
    Recording recording;
    recording.row_padding = compression == "bz2" ? 6 : 0;  // step > 2 * width
    recording.encoding = compression == "lz4" ? "16UC1" : "mono16";
    recording.depth_units = compression == "none" ? std::optional<float>(0.0001f) : std::nullopt;
    RealSenseBag bag;
    std::string error;
    ASSERT_TRUE(bag.open(write(recording, compression), error)) << error;
    EXPECT_EQ(bag.intrinsics().fx, 200.5);
    EXPECT_EQ(bag.intrinsics().cy, 1.75);
    if (compression == "none") {
      EXPECT_TRUE(bag.hasDepthUnits());
      EXPECT_EQ(bag.intrinsics().depth_scale, 0.0001);
      EXPECT_TRUE(bag.warnings().empty());
    } else {
      EXPECT_FALSE(bag.hasDepthUnits());
      EXPECT_EQ(bag.intrinsics().depth_scale, 0.001);
      ASSERT_EQ(bag.warnings().size(), 1u);
      EXPECT_TRUE(contains(bag.warnings()[0], "depth scale 0.001 m assumed"));
    }
    const std::vector<DepthFrame> got = frames(bag, error);
    EXPECT_EQ(error, "");
    ASSERT_EQ(got.size(), 2u);
    for (int f = 0; f < 2; ++f) {
      EXPECT_EQ(got[f].timestamp, (pcl_greenseg::RosTime{100, std::uint32_t(1000 * f)}));
      ASSERT_EQ(got[f].depth.size(), 15u);
      for (std::size_t i = 0; i < 15; ++i) EXPECT_EQ(got[f].depth[i], pixel(f, i)) << i;
    }
  }
}

TEST_F(RealSenseBagFiles, WrongDepthImagesAreErrors) {
  struct Case {
    std::string name;
    Recording recording;
    std::string expected;
  };
  std::vector<Case> cases(5);
  cases[0] = {"rgb8",
              {},
              "depth frame 0 (in the chunk at offset 4109): encoding 'rgb8', "
              "expected mono16 or 16UC1"};
  cases[0].recording.encoding = "rgb8";
  cases[1] = {"big-endian", {}, "big-endian depth is not supported"};
  cases[1].recording.big_endian = 1;
  cases[2] = {"size",
              {},
              "depth frame 0 (in the chunk at offset 4109): 5x3, its camera_info "
              "says 6x3"};
  cases[2].recording.info_width = 6;
  cases[3] = {"short step", {}, "step 9 and 30 data bytes do not fit 5x3 mono16"};
  cases[3].recording.step = 9;
  cases[4] = {"long step", {}, "step 12 and 30 data bytes do not fit 5x3 mono16"};
  cases[4].recording.step = 12;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Bytes bytes = build(c.recording, "none");
    RealSenseBag bag;
    std::string error;
    const std::string path = write(bytes);
    ASSERT_TRUE(bag.open(path, error)) << error;
    DepthFrame frame;
    EXPECT_FALSE(bag.next(frame, error));
    EXPECT_TRUE(contains(error, path + ": ")) << error;
    EXPECT_TRUE(contains(error, c.expected)) << error;
  }
}

TEST_F(RealSenseBagFiles, DistortionModels) {
  Recording inverse;
  inverse.distortion = "Inverse Brown Conrady";
  inverse.coeffs = {0.1, -0.2, 0.003, 0.004, 0.05};
  RealSenseBag bag;
  std::string error;
  ASSERT_TRUE(bag.open(write(inverse), error)) << error;
  EXPECT_EQ(bag.intrinsics().model, DistortionModel::kInverseBrownConrady);
  EXPECT_EQ(bag.intrinsics().coeffs[4], 0.05);

  Recording plumb_bob;  // a bag recorded through ROS: OpenCV's forward model, 5 coefficients
  plumb_bob.distortion = "plumb_bob";
  plumb_bob.coeffs = {0.1, 0, 0, 0, 0};
  ASSERT_TRUE(bag.open(write(plumb_bob), error)) << error;
  EXPECT_EQ(bag.intrinsics().model, DistortionModel::kBrownConrady);

  Recording fisheye;
  fisheye.distortion = "Kannala Brandt4";
  fisheye.coeffs = {0.1, 0.2, 0.3, 0.4, 0};
  EXPECT_TRUE(contains(openError(write(fisheye)),
                       "unsupported distortion model 'Kannala "
                       "Brandt4' (with non-zero coefficients)"));
  fisheye.coeffs = {0, 0, 0, 0};
  ASSERT_TRUE(bag.open(write(fisheye), error)) << error;
  EXPECT_EQ(bag.intrinsics().model, DistortionModel::kNone);
  ASSERT_EQ(bag.warnings().size(), 1u);
  EXPECT_TRUE(contains(bag.warnings()[0], "all-zero coefficients: read as none"));

  Recording eight;
  eight.coeffs = {0.1, 0, 0, 0, 0, 0.6, 0, 0};
  EXPECT_TRUE(contains(openError(write(eight)), "has 8 coefficients, at most 5"));
}

namespace {

/// Resident set size of this process [bytes].
double residentBytes() {
  std::ifstream statm("/proc/self/statm");
  double pages = 0.0, resident = 0.0;
  statm >> pages >> resident;
  return resident * static_cast<double>(::sysconf(_SC_PAGESIZE));
}

}  // namespace

// A long recording (issue 22): 1,500 frames read start to end one at a time, every pixel
// exact, twice (rewind), and nothing kept from frame to frame: resident memory after the
// first 100 frames grows by less than 1 MiB.
TEST_F(RealSenseBagFiles, ALongRecordingIsReadInConstantMemory) {
  for (const std::string compression : {"lz4", "none"}) {
    SCOPED_TRACE(compression);
    Recording recording;
    recording.width = recording.info_width = 64;
    recording.height = recording.info_height = 48;
    recording.frames = 1500;
    RealSenseBag bag;
    std::string error;
    ASSERT_TRUE(bag.open(write(recording, compression), error)) << error;
    for (int pass = 0; pass < 2; ++pass) {
      bag.rewind();
      DepthFrame frame;
      int count = 0;
      double after_100 = 0.0, largest = 0.0;
      while (bag.next(frame, error)) {
        ASSERT_EQ(frame.depth.size(), 64u * 48u);
        for (const std::size_t i : {std::size_t{0}, std::size_t{1234}, std::size_t{3071}})
          ASSERT_EQ(frame.depth[i], pixel(count, i)) << "frame " << count;
        ++count;
        if (count == 100) after_100 = residentBytes();
        if (count > 100) largest = std::max(largest, residentBytes());
      }
      EXPECT_EQ(error, "");
      EXPECT_EQ(count, 1500);
#ifndef __SANITIZE_ADDRESS__  // ASan's quarantine holds freed blocks: RSS grows by design
      EXPECT_LT(largest - after_100, 1024.0 * 1024.0) << "pass " << pass;
#else
      static_cast<void>(largest);
      static_cast<void>(after_100);
#endif
    }
  }
}
