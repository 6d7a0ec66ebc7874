#pragma once

// Runs the built command-line tools, each test in a fresh temporary folder, and reads back
// what they wrote.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>

#include "pcl_greenseg/common/point_types.h"

namespace pcl_greenseg::test {

namespace fs = std::filesystem;

/// Every 4th row and column of mOSD learn0, organized 160x120 (data/README.md).
inline const std::string kFixture =
    std::string(PCL_GREENSEG_TEST_DATA_DIR) + "/mosd_learn0_160x120.pcd";
/// learn0's calibrated mount: its line of mosd_learn/extrinsics_calibrated.txt.
inline const std::string kLearn0Transform =
    "0.004584,-0.600485,0.799623,0.000000,-0.999971,-0.007634,-0.000000,0.000000,0.006104,"
    "-0.799600,-0.600502,0.612619";

/// The exit status and everything a tool printed.
struct ToolRun {
  int status = -1;
  std::string out;
  std::string err;
};

inline std::string fileBytes(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

/// The lines of `text` (a last line without newline counts; no trailing empty line).
inline std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) lines.push_back(line);
  return lines;
}

/// How a failing tool must end: non-zero exit and exactly one line with "error" on stderr;
/// the only other lines allowed are the PCL-style "Loading ..." progress lines.
inline ::testing::AssertionResult failedWithOneErrorLine(const ToolRun& run) {
  if (run.status == 0) return ::testing::AssertionFailure() << "exit status 0; stderr: " << run.err;
  std::size_t errors = 0;
  for (const std::string& line : linesOf(run.err)) {
    if (line.find("error") != std::string::npos) {
      ++errors;
    } else if (line.rfind("Loading ", 0) != 0) {
      return ::testing::AssertionFailure() << "unexpected stderr line: " << line;
    }
  }
  if (errors != 1) return ::testing::AssertionFailure() << errors << " error lines: " << run.err;
  return ::testing::AssertionSuccess();
}

/// A PointGreenSeg cloud as a tool wrote it.
inline pcl::PointCloud<PointGreenSeg> readGreenSegCloud(const fs::path& path) {
  pcl::PCLPointCloud2 blob;
  pcl::PointCloud<PointGreenSeg> cloud;
  EXPECT_EQ(pcl::io::loadPCDFile(path.string(), blob), 0) << path;
  // PCL 1.13's fromPCLPointCloud2 takes &cloud[0] of an empty cloud (UBSan: a reference
  // to null); an empty output has nothing to convert.
  if (blob.width * blob.height > 0) pcl::fromPCLPointCloud2(blob, cloud);
  return cloud;
}

/// Each test gets its own empty folder, removed afterwards.
class ToolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("pcl_greenseg_" + std::string(test->test_suite_name()) +
                                        "_" + test->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "captured");
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// A path in the test's folder (not created).
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  /// Runs tools/<tool> with `args`, no shell interpretation of the arguments.
  ToolRun run(const std::string& tool, const std::vector<std::string>& args) const {
    const auto quoted = [](const std::string& word) {
      std::string text = "'";
      for (const char c : word) text += c == '\'' ? "'\\''" : std::string(1, c);
      return text + "'";
    };
    const fs::path out = dir_ / "captured" / "stdout", err = dir_ / "captured" / "stderr";
    std::ostringstream command;
    command << quoted(std::string(PCL_GREENSEG_TOOLS_DIR) + "/" + tool);
    for (const std::string& arg : args) command << ' ' << quoted(arg);
    command << " >" << quoted(out.string()) << " 2>" << quoted(err.string()) << " </dev/null";
    const int raw = std::system(command.str().c_str());
    ToolRun result;
    result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    result.out = fileBytes(out);
    result.err = fileBytes(err);
    return result;
  }

  fs::path dir_;
};

}  // namespace pcl_greenseg::test
