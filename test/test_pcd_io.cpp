#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <pcl/common/io.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/io/pcd_io.h"
#include "temp_folder.h"

namespace fs = std::filesystem;
using pcl_greenseg::loadPCD;
using pcl_greenseg::PCDCloud;
using pcl_greenseg::readTextFile;
using pcl_greenseg::savePCDAtomic;
using pcl_greenseg::toXYZL;
using pcl_greenseg::writeTextFileAtomic;

namespace {

const std::string kXyzHeader = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";

class PcdIo : public pcl_greenseg::test::TempFolderTest {
 protected:
  /// Every failure must be one line naming the file, whatever the input.
  void expectLoadFails(const std::string& path, const std::string& expected) const {
    PCDCloud cloud;
    std::string error;
    EXPECT_FALSE(loadPCD(path, cloud, error));
    EXPECT_EQ(error.rfind(path + ": ", 0), 0U) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    EXPECT_NE(error.find(expected), std::string::npos) << "error: " << error;
  }

  std::size_t filesInDir() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), {}));
  }
};

/// 4 x 3 organized cloud with distinct coordinates, labels and one NaN point.
pcl::PointCloud<pcl::PointXYZL> organizedCloud() {
  pcl::PointCloud<pcl::PointXYZL> cloud(4, 3);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    cloud[i].x = 0.25f * static_cast<float>(i) - 1.0f;
    cloud[i].y = -0.5f * static_cast<float>(i) + 0.125f;
    cloud[i].z = 1.0f + 1e-3f * static_cast<float>(i);
    cloud[i].label = static_cast<std::uint32_t>(i + 7);
  }
  cloud[5].x = cloud[5].y = cloud[5].z = std::numeric_limits<float>::quiet_NaN();
  cloud.is_dense = false;
  return cloud;
}

/// The file keeps every field bit for bit (PCL drops the struct padding, so compare values).
void expectSameValues(const pcl::PCLPointCloud2& blob,
                      const pcl::PointCloud<pcl::PointXYZL>& expected) {
  pcl::PointCloud<pcl::PointXYZL> actual;
  pcl::fromPCLPointCloud2(blob, actual);
  ASSERT_EQ(actual.width, expected.width);
  ASSERT_EQ(actual.height, expected.height);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(std::memcmp(actual[i].data, expected[i].data, 3 * sizeof(float)), 0) << i;
    EXPECT_EQ(actual[i].label, expected[i].label) << i;
  }
}

/// A labelled cloud with random coordinates and colours, every `nan_every`-th point NaN, and
/// struct padding (PointXYZRGBL's "_" bytes are not fields).
pcl::PointCloud<pcl::PointXYZRGBL> labelledCloud(std::uint32_t width, std::uint32_t height,
                                                 unsigned seed, std::size_t nan_every) {
  pcl::PointCloud<pcl::PointXYZRGBL> cloud(width, height);
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> coordinate(-2.0F, 2.0F);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    cloud[i].x = coordinate(random);
    cloud[i].y = coordinate(random);
    cloud[i].z = i % nan_every == 0 ? std::numeric_limits<float>::quiet_NaN() : coordinate(random);
    cloud[i].rgba = static_cast<std::uint32_t>(random());
    cloud[i].label = static_cast<std::uint32_t>(i % 5);
  }
  return cloud;
}

/// The VIEWPOINT the written-bytes tests use.
const Eigen::Vector4f kOrigin(0.4F, 0.0F, 0.5F, 0.0F);
const Eigen::Quaternionf kOrientation(0.92388F, 0.0F, 0.382683F, 0.0F);

TEST_F(PcdIo, RoundTripsAnOrganizedCloud) {
  const pcl::PointCloud<pcl::PointXYZL> original = organizedCloud();
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(original, blob);
  const Eigen::Vector4f origin(0.5f, -1.25f, 2.0f, 0.0f);
  const Eigen::Quaternionf orientation(0.5f, 0.5f, -0.5f, 0.5f);
  const std::string path = (dir_ / "cloud.pcd").string();
  std::string error;
  ASSERT_TRUE(savePCDAtomic(path, blob, origin, orientation, error)) << error;
  EXPECT_EQ(filesInDir(), 1U) << "the temporary file must be gone";

  PCDCloud loaded;
  ASSERT_TRUE(loadPCD(path, loaded, error)) << error;
  EXPECT_EQ(loaded.blob.width, 4U);
  EXPECT_EQ(loaded.blob.height, 3U);
  expectSameValues(loaded.blob, original);
  EXPECT_FALSE(loaded.blob.is_dense);
  EXPECT_TRUE(loaded.sensor_origin.isApprox(origin));
  EXPECT_TRUE(loaded.sensor_orientation.coeffs().isApprox(orientation.coeffs()));

  pcl::PointCloud<pcl::PointXYZL> xyzl;
  ASSERT_TRUE(toXYZL(loaded.blob, xyzl, error)) << error;
  ASSERT_EQ(xyzl.width, 4U);
  ASSERT_EQ(xyzl.height, 3U);
  EXPECT_FALSE(xyzl.is_dense);
  for (std::size_t i = 0; i < original.size(); ++i) {
    if (i == 5) {
      EXPECT_TRUE(std::isnan(xyzl[i].x) && std::isnan(xyzl[i].y) && std::isnan(xyzl[i].z));
    } else {
      EXPECT_EQ(xyzl[i].x, original[i].x) << i;
      EXPECT_EQ(xyzl[i].y, original[i].y) << i;
      EXPECT_EQ(xyzl[i].z, original[i].z) << i;
    }
    EXPECT_EQ(xyzl[i].label, 0U) << "the file's own labels are never copied";
  }
}

TEST_F(PcdIo, WritesTheBytesOfPclsCompressedWriter) {
  // GreenSeg's output fields, some NaN, and struct padding: the file is PCL's
  // writeBinaryCompressed's.
  const pcl::PointCloud<pcl::PointXYZRGBL> cloud = labelledCloud(64, 48, 7, 11);
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  std::ostringstream pcl_bytes;
  ASSERT_EQ(pcl::PCDWriter().writeBinaryCompressed(pcl_bytes, blob, kOrigin, kOrientation), 0);
  const std::string path = (dir_ / "compressed.pcd").string();
  std::string error, ours;
  ASSERT_TRUE(savePCDAtomic(path, blob, kOrigin, kOrientation, error)) << error;
  ASSERT_TRUE(readTextFile(path, ours, error)) << error;
  EXPECT_EQ(ours.size(), pcl_bytes.str().size());
  EXPECT_TRUE(ours == pcl_bytes.str());
}

TEST_F(PcdIo, BinaryFilesHoldTheFieldsWithoutPadding) {
  // PointXYZRGBL has 16 bytes of struct padding ("_" in PCL's writeBinary), which a point
  // type need not initialize: the file holds the fields packed, whatever those bytes hold,
  // and PCL reads the values back.
  const pcl::PointCloud<pcl::PointXYZRGBL> cloud = labelledCloud(32, 24, 11, 7);
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  ASSERT_EQ(blob.point_step, 32U);
  const std::string path = (dir_ / "a.pcd").string(), garbage_path = (dir_ / "b.pcd").string();
  std::string error, bytes, garbage_bytes;
  ASSERT_TRUE(
      savePCDAtomic(path, blob, kOrigin, kOrientation, error, pcl_greenseg::PCDEncoding::kBinary))
      << error;
  pcl::PCLPointCloud2 garbage = blob;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    std::memset(&garbage.data[i * 32 + 12], 0xA5, 4);  // after x y z
    std::memset(&garbage.data[i * 32 + 24], 0x5A, 8);  // after rgba and label
  }
  ASSERT_TRUE(savePCDAtomic(garbage_path, garbage, kOrigin, kOrientation, error,
                            pcl_greenseg::PCDEncoding::kBinary))
      << error;
  ASSERT_TRUE(readTextFile(path, bytes, error)) << error;
  ASSERT_TRUE(readTextFile(garbage_path, garbage_bytes, error)) << error;
  EXPECT_TRUE(bytes == garbage_bytes);
  const std::size_t data = bytes.find("\nDATA binary\n");
  ASSERT_NE(data, std::string::npos);
  EXPECT_NE(bytes.find("\nFIELDS x y z rgba label\n"), std::string::npos) << bytes.substr(0, data);
  EXPECT_EQ(bytes.size(), data + 13 + cloud.size() * 20);

  pcl::PointCloud<pcl::PointXYZRGBL> back;
  ASSERT_EQ(pcl::io::loadPCDFile(path, back), 0);
  ASSERT_EQ(back.width, 32U);
  ASSERT_EQ(back.height, 24U);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_EQ(std::memcmp(back[i].data, cloud[i].data, 3 * sizeof(float)), 0) << i;
    EXPECT_EQ(back[i].rgba, cloud[i].rgba) << i;
    EXPECT_EQ(back[i].label, cloud[i].label) << i;
  }
  PCDCloud ours;
  ASSERT_TRUE(loadPCD(path, ours, error)) << error;
  EXPECT_TRUE(ours.sensor_origin.isApprox(kOrigin));
}

TEST_F(PcdIo, BinaryFilesWithoutPaddingAreTheCloudsBytes) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  const pcl::PointCloud<pcl::PointXYZL> source = organizedCloud();
  pcl::copyPointCloud(source, cloud);
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  blob.fields.resize(3);  // x y z at 0 4 8 ...
  blob.point_step = 12;   // ... and nothing else: nothing to pack
  blob.row_step = 12 * blob.width;
  std::vector<std::uint8_t> data;
  for (const auto& p : cloud)
    for (const float v : {p.x, p.y, p.z}) {
      const auto* b = reinterpret_cast<const std::uint8_t*>(&v);
      data.insert(data.end(), b, b + 4);
    }
  blob.data = data;
  const std::string path = (dir_ / "xyz.pcd").string();
  std::string error, bytes;
  ASSERT_TRUE(savePCDAtomic(path, blob, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(),
                            error, pcl_greenseg::PCDEncoding::kBinary))
      << error;
  ASSERT_TRUE(readTextFile(path, bytes, error)) << error;
  const std::size_t body = bytes.find("\nDATA binary\n") + 13;
  ASSERT_EQ(bytes.size() - body, data.size());
  EXPECT_EQ(std::memcmp(bytes.data() + body, data.data(), data.size()), 0);
}

TEST_F(PcdIo, EncodingNamesAreThoseOfTheDataLine) {
  using pcl_greenseg::PCDEncoding;
  for (const PCDEncoding encoding : {PCDEncoding::kBinaryCompressed, PCDEncoding::kBinary}) {
    PCDEncoding parsed =
        encoding == PCDEncoding::kBinary ? PCDEncoding::kBinaryCompressed : PCDEncoding::kBinary;
    ASSERT_TRUE(pcl_greenseg::parseEncoding(pcl_greenseg::encodingName(encoding), parsed));
    EXPECT_EQ(parsed, encoding);
  }
  EXPECT_STREQ(pcl_greenseg::encodingName(PCDEncoding::kBinary), "binary");
  PCDEncoding untouched = PCDEncoding::kBinary;
  for (const char* bad : {"ascii", "Binary", "binary_compressed ", ""})
    EXPECT_FALSE(pcl_greenseg::parseEncoding(bad, untouched)) << bad;
  EXPECT_EQ(untouched, PCDEncoding::kBinary);
}

TEST_F(PcdIo, SaveReplacesAnExistingFile) {
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(organizedCloud(), blob);
  const std::string path = writeFile("cloud.pcd", "old content");
  std::string error;
  ASSERT_TRUE(
      savePCDAtomic(path, blob, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), error))
      << error;
  PCDCloud loaded;
  ASSERT_TRUE(loadPCD(path, loaded, error)) << error;
  expectSameValues(loaded.blob, organizedCloud());
}

TEST_F(PcdIo, EmptyCloudRoundTrips) {
  pcl::PointCloud<pcl::PointXYZL> empty;
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(empty, blob);
  const std::string path = (dir_ / "empty.pcd").string();
  std::string error;
  ASSERT_TRUE(
      savePCDAtomic(path, blob, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), error))
      << error;
  PCDCloud loaded;
  ASSERT_TRUE(loadPCD(path, loaded, error)) << error;
  EXPECT_TRUE(loaded.blob.data.empty());
  pcl::PointCloud<pcl::PointXYZL> xyzl;
  ASSERT_TRUE(toXYZL(loaded.blob, xyzl, error)) << error;
  EXPECT_TRUE(xyzl.empty());
}

TEST_F(PcdIo, LoadsTheRealMosdFrame) {
  const std::string path = PCL_GREENSEG_TEST_DATA_DIR "/mosd/learn0.pcd";
  ASSERT_TRUE(fs::exists(path)) << "missing data file " << path;
  PCDCloud cloud;
  std::string error;
  ASSERT_TRUE(loadPCD(path, cloud, error)) << error;
  EXPECT_EQ(cloud.blob.width, 640U);
  EXPECT_EQ(cloud.blob.height, 480U);
  ASSERT_EQ(cloud.blob.fields.size(), 5U);
  EXPECT_EQ(cloud.blob.fields[0].name, "label");
  pcl::PointCloud<pcl::PointXYZL> xyzl;
  ASSERT_TRUE(toXYZL(cloud.blob, xyzl, error)) << error;
  ASSERT_EQ(xyzl.size(), 307200U);
  EXPECT_EQ(xyzl.width, 640U);
  EXPECT_EQ(xyzl.height, 480U);
  std::size_t finite = 0;
  for (const pcl::PointXYZL& p : xyzl) {
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) ++finite;
    EXPECT_EQ(p.label, 0U);
  }
  EXPECT_GT(finite, 100000U);
  EXPECT_EQ(xyzl.is_dense, finite == xyzl.size());
}

TEST_F(PcdIo, ReadsAsciiWithoutPointsLine) {
  // POINTS may be left out: it is WIDTH x HEIGHT.
  const std::string path =
      writeFile("ascii.pcd", kXyzHeader + "WIDTH 2\nHEIGHT 1\nDATA ascii\n1 2 3\n4.5 -5 6e-1\n");
  PCDCloud cloud;
  std::string error;
  ASSERT_TRUE(loadPCD(path, cloud, error)) << error;
  pcl::PointCloud<pcl::PointXYZL> xyzl;
  ASSERT_TRUE(toXYZL(cloud.blob, xyzl, error)) << error;
  ASSERT_EQ(xyzl.size(), 2U);
  EXPECT_EQ(xyzl[1].x, 4.5f);
  EXPECT_EQ(xyzl[1].y, -5.0f);
  EXPECT_EQ(xyzl[1].z, 0.6f);
  EXPECT_TRUE(xyzl.is_dense);
}

TEST_F(PcdIo, IgnoresHeaderLookalikesInsideBinaryData) {
  // PCL's own header parser reads on after DATA and would take this as a 10^9-point claim.
  std::string data(12, '\0');
  const float one = 1.0f;
  std::memcpy(&data[0], &one, sizeof(one));
  const std::string path = writeFile(
      "lookalike.pcd",
      kXyzHeader + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n\nPOINTS 1000000000\n" + data);
  PCDCloud cloud;
  std::string error;
  ASSERT_TRUE(loadPCD(path, cloud, error)) << error;
  EXPECT_EQ(cloud.blob.width, 2U);
  EXPECT_EQ(cloud.blob.data.size(), 24U);
}

TEST_F(PcdIo, RejectsMissingFilesDirectoriesAndEmptyFiles) {
  expectLoadFails((dir_ / "missing.pcd").string(), "No such file");
  fs::create_directory(dir_ / "folder.pcd");
  expectLoadFails((dir_ / "folder.pcd").string(), "directory");
  expectLoadFails(writeFile("empty.pcd", ""), "empty");
}

TEST_F(PcdIo, RejectsRandomBytes) {
  std::mt19937 random(12345);
  for (int trial = 0; trial < 20; ++trial) {
    std::string bytes(static_cast<std::size_t>(1 + trial * 997), '\0');
    for (char& c : bytes) c = static_cast<char>(random());
    const std::string path = writeFile("random" + std::to_string(trial) + ".pcd", bytes);
    expectLoadFails(path, "");
  }
  expectLoadFails(writeFile("text.pcd", "hello world\n"), "unknown header keyword 'hello'");
}

TEST_F(PcdIo, RejectsClaimsTheDataCannotHold) {
  const std::string claim = "WIDTH 1000000000\nHEIGHT 1\nPOINTS 1000000000\n";
  expectLoadFails(writeFile("ascii.pcd", kXyzHeader + claim + "DATA ascii\n1 2 3\n"),
                  "header claims 1000000000 points (3 values each) but the file holds 6 bytes");
  expectLoadFails(
      writeFile("binary.pcd", kXyzHeader + claim + "DATA binary\n" + std::string(12, '\0')),
      "header claims 1000000000 points of 12 bytes (12000000000 bytes) but the file "
      "holds 12 bytes of data");
  expectLoadFails(
      writeFile("binary_compressed.pcd",
                kXyzHeader + claim + "DATA binary_compressed\n" + std::string(16, '\0')),
      "compressed block unpacks to 0 bytes");
  // A huge COUNT inflates every point the same way.
  expectLoadFails(writeFile("count.pcd",
                            "FIELDS v\nSIZE 1\nTYPE U\nCOUNT 100000000\n"
                            "WIDTH 1\nPOINTS 1\nDATA ascii\n1\n"),
                  "header claims 1 points (100000000 values each)");
  expectLoadFails(writeFile("wide.pcd",
                            "FIELDS v\nSIZE 8\nTYPE F\nCOUNT 4000000000\n"
                            "WIDTH 1\nPOINTS 1\nDATA binary\n1\n"),
                  "points of 32000000000 bytes are too large");
}

TEST_F(PcdIo, RejectsMisshapenAsciiData) {
  const std::string header = kXyzHeader + "WIDTH 3\nDATA ascii\n";
  expectLoadFails(writeFile("missing.pcd", header + "1.000000 2 3\n4 5 6.0000000\n"),
                  "header claims 3 points but the data has 2");
  expectLoadFails(writeFile("short.pcd", header + "1 2 3\n\n4 5\n7 8 9\n"),
                  "data line 3: 2 values, expected 3");
  expectLoadFails(writeFile("extra.pcd", header + "1 2 3\n4 5 6\n7 8 9\n1 1 1\n"),
                  "data line 4: more points than the header's 3");
}

TEST_F(PcdIo, RejectsTruncatedBinaryData) {
  expectLoadFails(writeFile("truncated.pcd", kXyzHeader + "WIDTH 10\nHEIGHT 1\nPOINTS 10\n" +
                                                 "DATA binary\n" + std::string(60, '\0')),
                  "(120 bytes) but the file holds 60 bytes of data");
}

TEST_F(PcdIo, RejectsTruncatedAndCorruptCompressedData) {
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(organizedCloud(), blob);
  const std::string path = (dir_ / "good.pcd").string();
  std::string error;
  ASSERT_TRUE(
      savePCDAtomic(path, blob, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), error))
      << error;
  std::string text;
  ASSERT_TRUE(readTextFile(path, text, error)) << error;
  const std::size_t data_start = text.find("DATA binary_compressed\n") + 23;
  ASSERT_LT(data_start + 8, text.size());

  expectLoadFails(writeFile("cut.pcd", text.substr(0, text.size() - 5)), "compressed block claims");
  expectLoadFails(writeFile("no_sizes.pcd", text.substr(0, data_start + 5)),
                  "lacks its 8-byte size header");
  std::string corrupt = text;
  for (std::size_t i = data_start + 8; i < corrupt.size(); ++i) corrupt[i] = '\xff';
  expectLoadFails(writeFile("corrupt.pcd", corrupt), "corrupt");
}

TEST_F(PcdIo, RejectsInconsistentHeaders) {
  expectLoadFails(writeFile("grid.pcd", kXyzHeader + "WIDTH 3\nHEIGHT 2\nPOINTS 5\nDATA ascii\n"),
                  "WIDTH x HEIGHT = 3 x 2 = 6 but POINTS is 5");
  expectLoadFails(writeFile("sizes.pcd",
                            "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n"
                            "1 2 3\n"),
                  "FIELDS, SIZE, TYPE and COUNT list 3, 2, 3 and 3 entries");
  expectLoadFails(writeFile("size3.pcd", "FIELDS x\nSIZE 3\nTYPE F\nWIDTH 1\nDATA ascii\n1\n"),
                  "bad SIZE value '3'");
  expectLoadFails(writeFile("type.pcd", "FIELDS x\nSIZE 4\nTYPE Q\nWIDTH 1\nDATA ascii\n1\n"),
                  "bad TYPE value 'Q'");
  expectLoadFails(writeFile("half.pcd", "FIELDS x\nSIZE 2\nTYPE F\nWIDTH 1\nDATA ascii\n1\n"),
                  "TYPE F needs SIZE 4 or 8");
  expectLoadFails(writeFile("kind.pcd", kXyzHeader + "WIDTH 1\nDATA binary_lzma\n"),
                  "DATA must be ascii, binary or binary_compressed");
  expectLoadFails(writeFile("nodata.pcd", kXyzHeader + "WIDTH 1\nPOINTS 1\n"), "no DATA line");
  expectLoadFails(writeFile("twice.pcd", kXyzHeader + "WIDTH 1\nWIDTH 1\nDATA ascii\n1 2 3\n"),
                  "line 7: second WIDTH line");
  expectLoadFails(writeFile("negative.pcd", kXyzHeader + "WIDTH -1\nDATA ascii\n1 2 3\n"),
                  "WIDTH needs one integer");
}

TEST_F(PcdIo, ToXyzlNeedsFloatXyz) {
  const std::string path = writeFile(
      "abc.pcd", "FIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  PCDCloud cloud;
  std::string error;
  ASSERT_TRUE(loadPCD(path, cloud, error)) << error;
  pcl::PointCloud<pcl::PointXYZL> xyzl;
  EXPECT_FALSE(toXYZL(cloud.blob, xyzl, error));
  EXPECT_EQ(error, "the cloud has no field 'x' (fields: a b c)");

  const std::string doubles =
      writeFile("double.pcd", "FIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n");
  ASSERT_TRUE(loadPCD(doubles, cloud, error)) << error;
  EXPECT_FALSE(toXYZL(cloud.blob, xyzl, error));
  EXPECT_EQ(error, "field 'x' is not a single float32 (datatype 8, count 1)");

  cloud.blob.data.resize(4);  // a blob from elsewhere that lies about its size
  cloud.blob.fields[0].datatype = cloud.blob.fields[1].datatype = cloud.blob.fields[2].datatype =
      pcl::PCLPointField::FLOAT32;
  EXPECT_FALSE(toXYZL(cloud.blob, xyzl, error));
  EXPECT_NE(error.find("cannot hold 1 x 1 points"), std::string::npos) << error;
}

TEST_F(PcdIo, SaveIntoMissingDirectoryFailsAndLeavesNothing) {
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(organizedCloud(), blob);
  const std::string path = (dir_ / "no_such_dir" / "out.pcd").string();
  std::string error;
  EXPECT_FALSE(
      savePCDAtomic(path, blob, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), error));
  EXPECT_EQ(error.rfind(path + ": cannot create ", 0), 0U) << error;
  EXPECT_NE(error.find("No such file or directory"), std::string::npos) << error;
  EXPECT_EQ(filesInDir(), 0U);

  // Renaming over a directory fails after the temporary file was written: it must go.
  fs::create_directory(dir_ / "taken.pcd");
  EXPECT_FALSE(savePCDAtomic((dir_ / "taken.pcd").string(), blob, Eigen::Vector4f::Zero(),
                             Eigen::Quaternionf::Identity(), error));
  EXPECT_NE(error.find("cannot rename"), std::string::npos) << error;
  EXPECT_EQ(filesInDir(), 1U);
}

TEST_F(PcdIo, SaveRejectsInconsistentBlobs) {
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(organizedCloud(), blob);
  blob.data.resize(blob.data.size() - 1);
  std::string error;
  EXPECT_FALSE(savePCDAtomic((dir_ / "bad.pcd").string(), blob, Eigen::Vector4f::Zero(),
                             Eigen::Quaternionf::Identity(), error));
  EXPECT_NE(error.find("do not match 4 x 3 points"), std::string::npos) << error;
  EXPECT_EQ(filesInDir(), 0U);
}

TEST_F(PcdIo, TextFilesRoundTripAtomically) {
  const std::string path = writeFile("notes.txt", "old");
  std::string error;
  ASSERT_TRUE(writeTextFileAtomic(path, "line one\nline two\n", error)) << error;
  std::string text;
  ASSERT_TRUE(readTextFile(path, text, error)) << error;
  EXPECT_EQ(text, "line one\nline two\n");
  EXPECT_EQ(filesInDir(), 1U);

  EXPECT_FALSE(readTextFile(dir_.string(), text, error));
  EXPECT_EQ(error, dir_.string() + ": is a directory, not a file");
  EXPECT_FALSE(writeTextFileAtomic((dir_ / "missing" / "x.txt").string(), "x", error));
}

}  // namespace
