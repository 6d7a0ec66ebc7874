// Every finding of the fuzz targets (fuzz/, docs/fuzzing.md), replayed from the input that
// found it (test/data/fuzz/) or a minimal form of it, with the exact outcome it must have now.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/intrinsics_io.h"
#include "pcl_greenseg/io/parameters_io.h"
#include "pcl_greenseg/io/realsense_bag.h"

namespace fs = std::filesystem;

namespace {

const fs::path kFuzzData =
    fs::path(PCL_GREENSEG_TEST_DATA_DIR).parent_path() / "test" / "data" / "fuzz";

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// yaml-cpp 0.7's YAML::LoadAll loops forever, allocating, on a ',' outside [] or {}: the
// parameter, extrinsics and intrinsics readers hung on such files until they ran out of memory.

TEST(FuzzRegressions, ParametersWithAStrayCommaAreAnErrorNotAHang) {
  const std::string text = readAll(kFuzzData / "parameters_stray_comma_hang.yaml");
  ASSERT_EQ(text.size(), 133u);
  pcl_greenseg::GreenSegParameters parameters;
  std::string error;
  EXPECT_FALSE(pcl_greenseg::parseParameters(text, parameters, error));
  EXPECT_EQ(error, "line 3, column 1: unexpected ',' (outside [] or {})");
}

TEST(FuzzRegressions, MinimalStrayCommaAtEveryPlaceOfTheDocument) {
  pcl_greenseg::GreenSegParameters parameters;
  std::string error;
  EXPECT_FALSE(pcl_greenseg::parseParameters(",", parameters, error));
  EXPECT_EQ(error, "line 1, column 1: unexpected ',' (outside [] or {})");
  EXPECT_FALSE(pcl_greenseg::parseParameters("# comment\n\n  ,,", parameters, error));
  EXPECT_EQ(error, "line 3, column 3: unexpected ',' (outside [] or {})");
  // Not the stray token: yaml-cpp's own errors and a real second document stay as they were.
  EXPECT_FALSE(pcl_greenseg::parseParameters("max_incline: 20\n,", parameters, error));
  EXPECT_EQ(error, "line 2: end of map not found");
  EXPECT_FALSE(
      pcl_greenseg::parseParameters("max_incline: 20\n---\nmax_incline: 25\n", parameters, error));
  EXPECT_EQ(error, "more than one YAML document");
  // A valid file still reads, and the empty document is still the empty mapping.
  ASSERT_TRUE(pcl_greenseg::parseParameters("max_incline: 20\n", parameters, error)) << error;
  EXPECT_EQ(parameters.max_incline, 20.0);
  ASSERT_TRUE(pcl_greenseg::parseParameters("# nothing\n", parameters, error)) << error;
  EXPECT_EQ(parameters.max_incline, 20.0);
}

TEST(FuzzRegressions, ExtrinsicsFileWithAStrayCommaIsAnErrorNotAHang) {
  const fs::path file = kFuzzData / "extrinsics_stray_comma_hang.yaml";
  ASSERT_EQ(readAll(file).size(), 8u);
  pcl_greenseg::Extrinsics extrinsics;
  std::string error;
  EXPECT_FALSE(pcl_greenseg::loadExtrinsicsFile(file.string(), extrinsics, error));
  EXPECT_EQ(error, file.string() + ": line 1, column 4: unexpected ',' (outside [] or {})");
}

TEST(FuzzRegressions, IntrinsicsWithTrailingItemsAreAnErrorNotAHang) {
  const fs::path file = kFuzzData / "intrinsics_stray_comma_hang.json";
  ASSERT_EQ(readAll(file).size(), 163u);
  pcl_greenseg::CameraIntrinsics intrinsics;
  std::string error;
  // The flow mapping closes on line 7; what follows it reads as further documents.
  EXPECT_FALSE(pcl_greenseg::loadIntrinsics(file.string(), intrinsics, error));
  EXPECT_EQ(error, file.string() + ": more than one YAML document");
  EXPECT_FALSE(pcl_greenseg::loadIntrinsics(file.string(), 640, 480, intrinsics, error));
  EXPECT_EQ(error, file.string() + ": more than one YAML document");
}

// The bag target's finding: a camera_info whose height reads 4160749580 was accepted, so
// RealSenseBag::intrinsics() failed CameraIntrinsics::validate() after a successful open.
TEST(FuzzRegressions, BagWhoseCameraInfoIsNoUsableIntrinsicsFailsToOpen) {
  const fs::path bag = kFuzzData / "bag_camera_info_height_4160749580.bag";
  ASSERT_TRUE(fs::exists(bag));
  pcl_greenseg::RealSenseBag reader;
  std::string error;
  EXPECT_FALSE(reader.open(bag.string(), error));
  EXPECT_NE(
      error.find(": camera_info: image size 16x4160749580 must be 1 to 65535 pixels per side"),
      std::string::npos)
      << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << "one line";
}

}  // namespace
