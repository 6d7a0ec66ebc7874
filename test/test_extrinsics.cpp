#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>

#include "pcl_greenseg/io/extrinsics.h"
#include "temp_folder.h"

namespace fs = std::filesystem;
using pcl_greenseg::Extrinsics;
using pcl_greenseg::fromXyzRpy;
using pcl_greenseg::loadExtrinsicsFile;
using pcl_greenseg::loadExtrinsicsTable;
using pcl_greenseg::parseTransform;
using pcl_greenseg::parseXyzRpy;
using pcl_greenseg::saveExtrinsicsFile;
using pcl_greenseg::validateRotation;

namespace {

/// The nominal mOSD mount (camera 0.59 m up, pitched 38.5 degrees down).
Eigen::Matrix4d nominalMosd() {
  Eigen::Matrix4d m;
  m << 0, -0.622515, 0.782608, 0,  //
      -1, 0, 0, 0,                 //
      0, -0.782608, -0.622515, 0.59, 0, 0, 0, 1;
  return m;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class ExtrinsicsFiles : public pcl_greenseg::test::TempFolderTest {
 protected:
  /// Loading `text` as an extrinsics file fails with one line naming the file.
  std::string loadFails(const std::string& text) const {
    const std::string path = writeFile("bad.yaml", text);
    Extrinsics e;
    std::string error;
    EXPECT_FALSE(loadExtrinsicsFile(path, e, error)) << text;
    EXPECT_EQ(error.rfind(path + ": ", 0), 0U) << error;
    EXPECT_FALSE(contains(error, "\n")) << error;
    return error;
  }
};

TEST(Extrinsics, NominalMosdMountIsZ059Pitch385) {
  const Extrinsics e = fromXyzRpy(0, 0, 0.59, 0, 38.5, 0);
  EXPECT_LT((e.matrix() - nominalMosd()).cwiseAbs().maxCoeff(), 1e-5) << e.matrix();
}

TEST(Extrinsics, ShippedNominalFileMatches) {
  // Beside the sources, wherever the build directory is.
  const fs::path file =
      fs::path(__FILE__).parent_path().parent_path() / "config" / "extrinsics_mosd_nominal.yaml";
  Extrinsics e;
  std::string error;
  ASSERT_TRUE(loadExtrinsicsFile(file.string(), e, error)) << error;
  EXPECT_EQ(e.matrix(), nominalMosd());
}

TEST(Extrinsics, XyzRpyFollowsRosConventions) {
  const Eigen::Vector3d optical_axis(0, 0, 1), optical_right(1, 0, 0), optical_down(0, 1, 0);
  const Extrinsics level = fromXyzRpy(1, 2, 3, 0, 0, 0);
  EXPECT_TRUE((level.linear() * optical_axis).isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE((level.linear() * optical_right).isApprox(Eigen::Vector3d(0, -1, 0)));
  EXPECT_TRUE((level.linear() * optical_down).isApprox(Eigen::Vector3d(0, 0, -1)));
  EXPECT_EQ(level.translation(), Eigen::Vector3d(1, 2, 3));

  // Positive pitch looks down; positive yaw turns left; positive roll tilts the image
  // right side down.
  const Eigen::Vector3d down = fromXyzRpy(0, 0, 0, 0, 90, 0).linear() * optical_axis;
  EXPECT_LT((down - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  const Eigen::Vector3d left = fromXyzRpy(0, 0, 0, 0, 0, 90).linear() * optical_axis;
  EXPECT_LT((left - Eigen::Vector3d(0, 1, 0)).norm(), 1e-12);
  const Eigen::Vector3d right = fromXyzRpy(0, 0, 0, 90, 0, 0).linear() * optical_right;
  EXPECT_LT((right - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
}

TEST(Extrinsics, ValidateRotation) {
  EXPECT_EQ(validateRotation(Eigen::Matrix3d::Identity()), "");
  EXPECT_EQ(validateRotation(nominalMosd().topLeftCorner<3, 3>()), "");
  Eigen::Matrix3d almost = Eigen::Matrix3d::Identity();
  almost(0, 1) = 2e-4;
  EXPECT_EQ(validateRotation(almost), "");
  almost(0, 1) = 2e-2;
  EXPECT_TRUE(contains(validateRotation(almost), "not orthonormal"));
  EXPECT_TRUE(contains(validateRotation(Eigen::Vector3d(1, 1, -1).asDiagonal()),
                       "determinant -1 (a reflection"));
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(validateRotation(nan), "the rotation has non-finite elements");
}

TEST(Extrinsics, ParseTransform) {
  Extrinsics e;
  std::string error;
  ASSERT_TRUE(parseTransform("0,-1,0,0.1, 1,0,0,-0.2, 0,0,1,+3e-1", e, error)) << error;
  Eigen::Matrix4d expected;
  expected << 0, -1, 0, 0.1, 1, 0, 0, -0.2, 0, 0, 1, 0.3, 0, 0, 0, 1;
  EXPECT_EQ(e.matrix(), expected);

  EXPECT_FALSE(parseTransform("1,0,0,0,0,1,0,0,0,0,1", e, error));
  EXPECT_EQ(error, "expected 12 comma-separated numbers (row-major [R|t]), got 11");
  EXPECT_FALSE(parseTransform("1,0,0,0,0,1,0,0,0,0,1,0,", e, error));
  EXPECT_TRUE(contains(error, "got 13")) << error;
  EXPECT_FALSE(parseTransform("1,0,0,0,0,1,0,0,0,0,1,0.5m", e, error));
  EXPECT_EQ(error, "item 12 ('0.5m') is not a finite number");
  EXPECT_FALSE(parseTransform("2,0,0,0,0,2,0,0,0,0,2,0", e, error));
  EXPECT_TRUE(contains(error, "not orthonormal")) << error;
  EXPECT_FALSE(parseTransform("1,0,0,0,0,1,0,0,0,0,-1,0", e, error));
  EXPECT_TRUE(contains(error, "reflection")) << error;
  EXPECT_FALSE(parseTransform("", e, error));
}

TEST(Extrinsics, ParseXyzRpy) {
  Extrinsics e;
  std::string error;
  ASSERT_TRUE(parseXyzRpy("0, 0, 0.59, 0, 38.5, 0", e, error)) << error;
  EXPECT_TRUE(e.isApprox(fromXyzRpy(0, 0, 0.59, 0, 38.5, 0), 1e-15));
  EXPECT_FALSE(parseXyzRpy("0,0,0.59", e, error));
  EXPECT_EQ(error, "expected 6 comma-separated numbers (x,y,z,roll,pitch,yaw), got 3");
  EXPECT_FALSE(parseXyzRpy("0,0,0.59,0,nan,0", e, error));
}

TEST_F(ExtrinsicsFiles, LoadsMatrixXyzRpyAndJsonForms) {
  Extrinsics e;
  std::string error;
  ASSERT_TRUE(loadExtrinsicsFile(writeFile("m.yaml",
                                           "matrix: [0, -0.622515, 0.782608, 0,\n"
                                           "  -1, 0, 0, 0,\n"
                                           "  0, -0.782608, -0.622515, 0.59]\n"),
                                 e, error))
      << error;
  EXPECT_EQ(e.matrix(), nominalMosd());

  ASSERT_TRUE(loadExtrinsicsFile(
      writeFile("p.yaml", "# nominal\nx: 0\ny: 0\nz: 0.59\nroll: 0\npitch: 38.5\nyaw: 0\n"), e,
      error))
      << error;
  EXPECT_TRUE(e.isApprox(fromXyzRpy(0, 0, 0.59, 0, 38.5, 0), 1e-15));

  ASSERT_TRUE(loadExtrinsicsFile(
      writeFile("j.json", R"({"matrix": [1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0.25]})"), e, error))
      << error;
  EXPECT_EQ(e.translation(), Eigen::Vector3d(0.5, 0, 0.25));
}

TEST_F(ExtrinsicsFiles, RejectsBadFiles) {
  EXPECT_TRUE(contains(loadFails("matrix: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n"),
                       "'matrix' (line 1): expected a list of 12 numbers, got 11"));
  EXPECT_TRUE(contains(loadFails("matrix: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0]\n"), "reflection"));
  EXPECT_TRUE(contains(loadFails("x: 0\ny: 0\nz: 0.59\nroll: 0\npitch: 38.5\nfoo: 1\n"),
                       "unknown key 'foo' (line 6)"));
  EXPECT_TRUE(contains(loadFails("x: 0\ny: 0\nz: 0.59\nroll: 0\npitch: 38.5\n"), "missing 'yaw'"));
  EXPECT_TRUE(contains(loadFails("x: 0\ny: 0\nz: '0.59'\nroll: 0\npitch: 38.5\nyaw: 0\n"),
                       "'z' (line 3): expected a number, got the string '0.59'"));
  EXPECT_TRUE(
      contains(loadFails("x: 0\nmatrix: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]\n"), "not both"));
  EXPECT_TRUE(contains(loadFails("matrix: [1, 0, 0\n"), "line 2"));
  EXPECT_TRUE(contains(loadFails(""), "no extrinsics"));
  EXPECT_TRUE(contains(loadFails("- 1\n- 2\n"), "expected a mapping"));

  Extrinsics e;
  std::string error;
  EXPECT_FALSE(loadExtrinsicsFile((dir_ / "missing.yaml").string(), e, error));
  EXPECT_TRUE(contains(error, "No such file")) << error;
}

TEST_F(ExtrinsicsFiles, SaveLoadRoundTripsExactly) {
  const Extrinsics original = fromXyzRpy(0.01, -0.02, 0.587888, 1.5, 41.25, -3.0);
  const std::string path = (dir_ / "saved.yaml").string();
  std::string error;
  ASSERT_TRUE(saveExtrinsicsFile(path, original, error)) << error;
  Extrinsics loaded;
  ASSERT_TRUE(loadExtrinsicsFile(path, loaded, error)) << error;
  EXPECT_EQ(loaded.matrix(), original.matrix());

  Extrinsics mirror = Extrinsics::Identity();
  mirror.linear() = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  EXPECT_FALSE(saveExtrinsicsFile(path, mirror, error));
  EXPECT_TRUE(contains(error, "reflection")) << error;
}

TEST(Extrinsics, LoadsTheCalibratedMosdTable) {
  // All 45 mOSD learn frames' mounts, as shared/data/mosd_learn holds them.
  const std::string path = PCL_GREENSEG_TEST_DATA_DIR "/mosd/extrinsics_calibrated_all.txt";
  ASSERT_TRUE(fs::exists(path)) << "missing data file " << path;
  std::map<std::string, Extrinsics> table;
  std::string error;
  ASSERT_TRUE(loadExtrinsicsTable(path, table, error)) << error;
  EXPECT_EQ(table.size(), 45U);
  ASSERT_EQ(table.count("learn0.pcd"), 1U);
  const Extrinsics& learn0 = table.at("learn0.pcd");
  EXPECT_EQ(learn0.translation().z(), 0.612619);
  EXPECT_EQ(learn0.linear()(0, 0), 0.004584);
  EXPECT_EQ(learn0.linear()(2, 2), -0.600502);
  EXPECT_EQ(table.count("learn44.pcd"), 1U);
}

TEST_F(ExtrinsicsFiles, TableErrorsNameTheLine) {
  const std::string good = "a.pcd 1 0 0 0 0 1 0 0 0 0 1 0.5  # level\n";
  std::map<std::string, Extrinsics> table;
  std::string error;
  ASSERT_TRUE(loadExtrinsicsTable(writeFile("t.txt", "# header\n\n" + good), table, error))
      << error;
  ASSERT_EQ(table.size(), 1U);
  EXPECT_EQ(table.at("a.pcd").translation().z(), 0.5);

  const std::string path = writeFile("t.txt", good + "b.pcd 1 0 0 0 0 1 0 0 0 0 1\n");
  EXPECT_FALSE(loadExtrinsicsTable(path, table, error));
  EXPECT_EQ(error, path +
                       ": line 2: expected a name and 12 numbers (r00 r01 r02 tx ... tz), got "
                       "12 fields");
  EXPECT_FALSE(loadExtrinsicsTable(writeFile("t.txt", good + "b.pcd 1 0 0 0 0 1 0 0 0 0 1 x\n"),
                                   table, error));
  EXPECT_EQ(error, path + ": line 2: value 12 ('x') is not a finite number");
  EXPECT_FALSE(loadExtrinsicsTable(writeFile("t.txt", good + good), table, error));
  EXPECT_EQ(error, path + ": line 2: 'a.pcd' repeated (first on line 1)");
  EXPECT_FALSE(
      loadExtrinsicsTable(writeFile("t.txt", "m.pcd 1 0 0 0 0 1 0 0 0 0 -1 0\n"), table, error));
  EXPECT_TRUE(contains(error, path + ": line 1: m.pcd: the rotation has determinant -1")) << error;
  EXPECT_FALSE(loadExtrinsicsTable(writeFile("t.txt", "# nothing\n"), table, error));
  EXPECT_EQ(error, path + ": the table has no entries");
  EXPECT_EQ(table.size(), 1U) << "a failed load leaves the table alone";
}

}  // namespace
