#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "pcl_greenseg/io/intrinsics_io.h"
#include "temp_folder.h"

namespace fs = std::filesystem;
using pcl_greenseg::CameraIntrinsics;
using pcl_greenseg::DistortionModel;
using pcl_greenseg::loadIntrinsics;

namespace {

const std::string kConfig = std::string(PCL_GREENSEG_TEST_DATA_DIR) + "/../config/";
const std::string kData = PCL_GREENSEG_TEST_DATA_DIR;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// A camera_info file as ROS's camera_calibration writes it (D435 depth, plumb_bob).
const char* const kCameraInfo = R"(image_width: 640
image_height: 480
camera_name: depth
camera_matrix:
  rows: 3
  cols: 3
  data: [390.431, 0, 331.388, 0, 390.431, 242.187, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.1, -0.2, 0.001, -0.002, 0.05]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [390.431, 0, 331.388, 0, 0, 390.431, 242.187, 0, 0, 0, 1, 0]
)";

const char* const kJson = R"({"width": 640, "height": 480, "fx": 390.431, "fy": 390.5,
 "cx": 331.388, "cy": 242.187, "model": "inverse_brown_conrady",
 "coeffs": [0.1, 0.2, 0.3, 0.4, 0.5], "depth_scale": 0.0002})";

class IntrinsicsFiles : public pcl_greenseg::test::TempFolderTest {
 protected:
  CameraIntrinsics loads(const std::string& text, const std::string& name = "k.yaml") const {
    CameraIntrinsics k;
    std::string error;
    EXPECT_TRUE(loadIntrinsics(writeFile(name, text), k, error)) << error << "\n" << text;
    return k;
  }

  /// Loading `text` fails with one line that names the file and contains `part`.
  void fails(const std::string& text, const std::string& part) const {
    const std::string path = writeFile("bad.yaml", text);
    CameraIntrinsics k;
    std::string error;
    EXPECT_FALSE(loadIntrinsics(path, k, error)) << text;
    EXPECT_EQ(error.rfind(path + ": ", 0), 0U) << error;
    EXPECT_FALSE(contains(error, "\n")) << error;
    EXPECT_TRUE(contains(error, part)) << "'" << part << "' not in: " << error;
  }
};

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

}  // namespace

TEST_F(IntrinsicsFiles, ShippedConfigFiles) {
  struct Expected {
    const char* file;
    std::uint32_t width, height;
    double fx, fy, cx, cy, depth_scale;
    DistortionModel model;
  };
  const Expected expected[] = {
      {"intrinsics_d435_640x480.json", 640, 480, 390.431, 390.431, 331.388, 242.187, 0.001,
       DistortionModel::kBrownConrady},
      {"intrinsics_tum_fr1.json", 640, 480, 525.0, 525.0, 319.5, 239.5, 0.0002,
       DistortionModel::kNone},
      {"intrinsics_nyu_crop.json", 560, 425, 518.9, 519.5, 285.6, 208.7, 0.001,
       DistortionModel::kNone},
      {"intrinsics_cape_ir.json", 640, 480, 575.92685448804468, 576.40791601093247,
       315.15026356388171, 230.58580662101753, 0.001, DistortionModel::kNone},
  };
  for (const Expected& e : expected) {
    CameraIntrinsics k;
    std::string error;
    ASSERT_TRUE(loadIntrinsics(kConfig + e.file, k, error)) << error;
    EXPECT_EQ(k.width, e.width) << e.file;
    EXPECT_EQ(k.height, e.height) << e.file;
    EXPECT_EQ(k.fx, e.fx) << e.file;
    EXPECT_EQ(k.fy, e.fy) << e.file;
    EXPECT_EQ(k.cx, e.cx) << e.file;
    EXPECT_EQ(k.cy, e.cy) << e.file;
    EXPECT_EQ(k.depth_scale, e.depth_scale) << e.file;
    EXPECT_EQ(k.model, e.model) << e.file;
    for (double c : k.coeffs) EXPECT_EQ(c, 0.0) << e.file;
  }
}

TEST_F(IntrinsicsFiles, CameraInfoYaml) {
  const CameraIntrinsics k = loads(kCameraInfo);
  EXPECT_EQ(k.width, 640U);
  EXPECT_EQ(k.height, 480U);
  EXPECT_EQ(k.fx, 390.431);
  EXPECT_EQ(k.fy, 390.431);
  EXPECT_EQ(k.cx, 331.388);
  EXPECT_EQ(k.cy, 242.187);
  EXPECT_EQ(k.model, DistortionModel::kBrownConrady);
  EXPECT_EQ(k.coeffs, (std::array<double, 5>{0.1, -0.2, 0.001, -0.002, 0.05}));
  EXPECT_EQ(k.depth_scale, 0.001);  // camera_info has no depth units: the RealSense default

  // The RealSense names and none.
  EXPECT_EQ(loads(replaced(kCameraInfo, "plumb_bob", "inverse_brown_conrady")).model,
            DistortionModel::kInverseBrownConrady);
  EXPECT_EQ(loads(replaced(kCameraInfo, "plumb_bob", "modified_brown_conrady")).model,
            DistortionModel::kInverseBrownConrady);
  EXPECT_EQ(loads(replaced(kCameraInfo, "plumb_bob", "brown_conrady")).model,
            DistortionModel::kBrownConrady);
  const std::string zeros =
      replaced(kCameraInfo, "[0.1, -0.2, 0.001, -0.002, 0.05]", "[0, 0, 0, 0, 0]");
  EXPECT_EQ(loads(replaced(zeros, "plumb_bob", "none")).model, DistortionModel::kNone);
  EXPECT_EQ(loads(replaced(zeros, "plumb_bob", "\"\"")).model, DistortionModel::kNone);
  // A rectified camera_info: model none, D empty.
  const std::string rectified =
      replaced(replaced(kCameraInfo, "plumb_bob", "none"),
               "  rows: 1\n  cols: 5\n  data: [0.1, -0.2, 0.001, -0.002, 0.05]", "  data: []");
  EXPECT_EQ(loads(rectified).model, DistortionModel::kNone);
  // The depth-units extension.
  EXPECT_EQ(loads(std::string(kCameraInfo) + "depth_scale: 0.0002\n").depth_scale, 0.0002);
}

TEST_F(IntrinsicsFiles, SmallJson) {
  const CameraIntrinsics k = loads(kJson, "k.json");
  EXPECT_EQ(k.width, 640U);
  EXPECT_EQ(k.fy, 390.5);
  EXPECT_EQ(k.model, DistortionModel::kInverseBrownConrady);
  EXPECT_EQ(k.coeffs, (std::array<double, 5>{0.1, 0.2, 0.3, 0.4, 0.5}));
  EXPECT_EQ(k.depth_scale, 0.0002);
  // Only the geometry is required.
  const CameraIntrinsics minimal =
      loads(R"({"width": 8, "height": 6, "fx": 5, "fy": 5, "cx": 3.5, "cy": 2.5})");
  EXPECT_EQ(minimal.model, DistortionModel::kNone);
  EXPECT_EQ(minimal.depth_scale, 0.001);
}

TEST_F(IntrinsicsFiles, SaveLoadsBackExactly) {
  CameraIntrinsics k = loads(kJson, "k.json");
  k.fx = 390.43099975585938;  // a float from a .bag, printed exactly
  std::string error;
  const std::string path = (dir_ / "saved.json").string();
  ASSERT_TRUE(pcl_greenseg::saveIntrinsicsJson(path, k, error)) << error;
  CameraIntrinsics back;
  ASSERT_TRUE(loadIntrinsics(path, back, error)) << error;
  EXPECT_EQ(back.width, k.width);
  EXPECT_EQ(back.height, k.height);
  EXPECT_EQ(back.fx, k.fx);
  EXPECT_EQ(back.fy, k.fy);
  EXPECT_EQ(back.cx, k.cx);
  EXPECT_EQ(back.cy, k.cy);
  EXPECT_EQ(back.model, k.model);
  EXPECT_EQ(back.coeffs, k.coeffs);
  EXPECT_EQ(back.depth_scale, k.depth_scale);

  k.fx = -1.0;
  EXPECT_FALSE(pcl_greenseg::saveIntrinsicsJson((dir_ / "bad.json").string(), k, error));
  EXPECT_FALSE(fs::exists(dir_ / "bad.json"));
}

TEST_F(IntrinsicsFiles, MissingKeys) {
  fails(replaced(kJson, "\"fx\": 390.431, ", ""), "missing key 'fx'");
  fails(replaced(kJson, "\"height\": 480, ", ""), "missing key 'height'");
  fails(replaced(kCameraInfo, "image_height: 480\n", ""), "missing key 'image_height'");
  fails(replaced(kCameraInfo, "  data: [390.431, 0, 331.388, 0, 390.431, 242.187, 0, 0, 1]\n", ""),
        "'camera_matrix' (line 4): missing key 'data'");
}

TEST_F(IntrinsicsFiles, WrongTypes) {
  fails(replaced(kJson, "390.431", "\"390.431\""),
        "'fx' (line 1): expected a number, got the string");
  fails(replaced(kJson, "390.431", "[390.431]"), "'fx' (line 1): expected a number, got a list");
  fails(replaced(kJson, "640", "640.5"), "'width' (line 1): expected an integer");
  fails(replaced(kJson, "[0.1, 0.2, 0.3, 0.4, 0.5]", "[0.1, 0.2, 0.3, 0.4]"),
        "'coeffs' (line 3): expected 5 numbers, got 4");
  fails(replaced(kJson, "[0.1, 0.2, 0.3, 0.4, 0.5]", "[0.1, \"x\", 0.3, 0.4, 0.5]"),
        "'coeffs' (line 3): item 2 is not a number");
  fails(replaced(kJson, "inverse_brown_conrady", "kannala_brandt4"),
        "'model' (line 2): unsupported distortion model 'kannala_brandt4'");
  fails(replaced(kCameraInfo, "plumb_bob", "rational_polynomial"),
        "'distortion_model' (line 8): unsupported distortion model");
  fails(replaced(kCameraInfo, "camera_matrix:\n  rows: 3", "camera_matrix:\n  rows: 4"),
        "'rows' (line 5): expected 3");
  fails(replaced(kCameraInfo, "0, 390.431, 242.187, 0, 0, 1]", "0, 390.431, 242.187, 0, 0]"),
        "'data' (line 7): expected 9 numbers, got 8");
  fails(replaced(kCameraInfo, "[390.431, 0, 331.388", "[390.431, 0.5, 331.388"), "no skew");
  fails(replaced(kCameraInfo, "image_width: 640", "image_width: [640]"),
        "'image_width' (line 1): expected an integer in [1, 65535], got a list");
  fails("[1, 2, 3]", "expected one mapping");
  fails("{\"width\": 640,", "line");  // a syntax error, with yaml-cpp's line
  fails("", "empty file");
  fails(std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16), "a binary file");
}

TEST_F(IntrinsicsFiles, InvalidValues) {
  fails(replaced(kJson, "\"width\": 640", "\"width\": 0"),
        "'width' (line 1): expected an integer in [1, 65535], got '0'");
  fails(replaced(kJson, "\"height\": 480", "\"height\": 70000"), "'height' (line 1)");
  fails(replaced(kJson, "\"fx\": 390.431", "\"fx\": -390.431"),
        "'fx' (line 1): expected a positive number");
  fails(replaced(kJson, "0.0002", "0"), "'depth_scale' (line 3): expected a positive number");
  fails(replaced(kJson, "inverse_brown_conrady", "none"),
        "'coeffs' (line 3): non-zero distortion coefficients with distortion model none");
  fails(replaced(kCameraInfo, "[390.431, 0, 331.388", "[0, 0, 331.388"),
        "'camera_matrix' (line 4): the focal lengths");
}

TEST_F(IntrinsicsFiles, UnknownAndRepeatedKeys) {
  fails(replaced(kJson, "\"fy\"", "\"fyy\""), "unknown key 'fyy' (line 1)");
  fails(replaced(kCameraInfo, "camera_name", "camera_nam"), "unknown key 'camera_nam' (line 3)");
  fails(std::string(kCameraInfo) + "image_width: 320\n", "'image_width' (line 21): repeated");
}

TEST_F(IntrinsicsFiles, ImageSizeOverload) {
  const std::string path = writeFile("k.json", kJson);
  CameraIntrinsics k;
  std::string error;
  EXPECT_TRUE(loadIntrinsics(path, 640, 480, k, error)) << error;
  EXPECT_FALSE(loadIntrinsics(path, 320, 240, k, error));
  EXPECT_TRUE(contains(error, "intrinsics for 640x480, the image is 320x240")) << error;
}

TEST_F(IntrinsicsFiles, MissingFile) {
  CameraIntrinsics k;
  std::string error;
  EXPECT_FALSE(loadIntrinsics((dir_ / "nothing.json").string(), k, error));
  EXPECT_EQ(error.rfind((dir_ / "nothing.json").string() + ": ", 0), 0U) << error;
}

TEST_F(IntrinsicsFiles, CapeOpenCvStorage) {
  const std::string path = kData + "/rgbd/cape_tunnel_calib.xml";
  CameraIntrinsics k;
  std::string error;
  // The file has no image size.
  EXPECT_FALSE(loadIntrinsics(path, k, error));
  EXPECT_TRUE(contains(error, "does not record the image size")) << error;
  ASSERT_TRUE(loadIntrinsics(path, 640, 480, k, error)) << error;
  EXPECT_EQ(k.width, 640U);
  EXPECT_EQ(k.fx, 5.7592685448804468e+02);  // the IR camera, not the RGB one
  EXPECT_EQ(k.fy, 5.7640791601093247e+02);
  EXPECT_EQ(k.cx, 3.1515026356388171e+02);
  EXPECT_EQ(k.cy, 2.3058580662101753e+02);
  EXPECT_EQ(k.model, DistortionModel::kBrownConrady);
  EXPECT_EQ(k.coeffs[0], -4.5096285298902479e-02);
  EXPECT_EQ(k.coeffs[4], -1.0147872415919272e+00);
  EXPECT_EQ(k.depth_scale, 0.001);
}

TEST_F(IntrinsicsFiles, OpenCvCalibrationSampleXml) {
  const CameraIntrinsics k = loads(R"(<?xml version="1.0"?>
<opencv_storage>
<!-- <camera_matrix> in a comment is no matrix -->
<image_width>640</image_width>
<image_height>480</image_height>
<camera_matrix type_id="opencv-matrix"><rows>3</rows><cols>3</cols><dt>d</dt>
  <data>500. 0. 319.5 0. 501. 239.5 0. 0. 1.</data></camera_matrix>
</opencv_storage>
)",
                                   "calib.xml");
  EXPECT_EQ(k.width, 640U);
  EXPECT_EQ(k.fx, 500.0);
  EXPECT_EQ(k.cy, 239.5);
  EXPECT_EQ(k.model, DistortionModel::kNone);
  fails(
      "<opencv_storage><camera_matrix><rows>3</rows><cols>3</cols><data>1 2 3</data>"
      "</camera_matrix></opencv_storage>",
      "<camera_matrix>: expected 9 numbers, got 3");
  fails("<something/>", "unrecognised XML intrinsics");
}

TEST_F(IntrinsicsFiles, PclIntrinsicsXml) {
  const std::string path = kData + "/pcl_floor/tiff/intrinsics.xml";
  CameraIntrinsics k;
  std::string error;
  ASSERT_TRUE(loadIntrinsics(path, 640, 480, k, error)) << error;
  EXPECT_EQ(k.fx, 525.0);
  EXPECT_EQ(k.fy, 525.0);
  EXPECT_EQ(k.cx, 320.0);
  EXPECT_EQ(k.cy, 240.0);
  EXPECT_EQ(k.depth_scale, 0.001);
  EXPECT_EQ(k.model, DistortionModel::kNone);
  fails("<depth><focal_length_x>525</focal_length_x></depth>", "<depth>: missing <focal_length_y>");
}
