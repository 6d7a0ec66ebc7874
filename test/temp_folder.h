#pragma once

// A fresh temporary folder per test, removed afterwards: the fixture of every reader test
// that writes files to read back.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace pcl_greenseg::test {

class TempFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/pcl_greenseg_test.XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// A path in the folder (not created).
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  /// Writes `bytes` (text or binary) to `name` in the folder and returns its path.
  std::string writeFile(const std::string& name, const std::string& bytes) const {
    const std::string file = path(name);
    std::ofstream(file, std::ios::binary) << bytes;
    return file;
  }

  std::filesystem::path dir_;
};

}  // namespace pcl_greenseg::test
