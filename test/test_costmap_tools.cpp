// pcl_greenseg -grid, pcl_greenseg_costmap and pcl_greenseg_grid_eval on the bundled mOSD
// frame (table = ground, objects = obstacles): what they write, and how they refuse.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pcl_greenseg/mapping/map_server_io.h"
#include "tool_test_support.h"

namespace pcl_greenseg::test {
namespace {

class CostmapTools : public ToolTest {
 protected:
  /// The fixture segmented into `folder`/<name> for each name.
  void segmentInto(const std::string& folder, const std::vector<std::string>& names) {
    fs::create_directories(path(folder));
    const ToolRun r = run(
        "pcl_greenseg", {kFixture, path(folder + "/" + names[0]), "-transform", kLearn0Transform});
    ASSERT_EQ(r.status, 0) << r.err;
    for (std::size_t k = 1; k < names.size(); ++k)
      fs::copy_file(path(folder + "/" + names[0]), path(folder + "/" + names[k]));
  }
};

std::size_t count(const OccupancyGrid& grid, std::int8_t value) {
  std::size_t n = 0;
  for (const auto cell : grid.data) n += cell == value;
  return n;
}

TEST_F(CostmapTools, GreenSegWritesTheFramesGrid) {
  const ToolRun r =
      run("pcl_greenseg", {kFixture, path("out.pcd"), "-transform", kLearn0Transform, "-grid",
                           path("grid.yaml"), "-grid_size", "4", "-grid_resolution", "0.02"});
  ASSERT_EQ(r.status, 0) << r.err;
  OccupancyGrid grid;
  std::string error;
  ASSERT_TRUE(loadMapServer(path("grid.yaml"), grid, error)) << error;
  EXPECT_EQ(grid.width, 200U);
  EXPECT_EQ(grid.height, 200U);
  EXPECT_DOUBLE_EQ(grid.origin_x, -2.0);
  EXPECT_GT(count(grid, kCellFree), 100U);     // the table
  EXPECT_GT(count(grid, kCellOccupied), 10U);  // the objects on it
  EXPECT_TRUE(fs::exists(path("grid.png")));
}

TEST_F(CostmapTools, BadGridParametersWriteNothing) {
  const std::vector<std::vector<std::string>> bad = {
      {"-grid_resolution", "0"},
      {"-grid_resolution", "-0.05"},
      {"-grid_resolution", "0.0001", "-grid_size", "100"},
      {"-grid_size", "0,3"},
      {"-grid_origin", "1"},
      {"-grid_min_obstacle_points", "0"},
  };
  for (const auto& options : bad) {
    std::vector<std::string> args = {kFixture,         path("out.pcd"), "-transform",
                                     kLearn0Transform, "-grid",         path("grid.yaml")};
    args.insert(args.end(), options.begin(), options.end());
    const ToolRun r = run("pcl_greenseg", args);
    EXPECT_TRUE(failedWithOneErrorLine(r)) << options[0] << " " << options[1];
    EXPECT_FALSE(fs::exists(path("out.pcd")));
    EXPECT_FALSE(fs::exists(path("grid.yaml")));
    EXPECT_FALSE(fs::exists(path("grid.pgm")));
  }
  const ToolRun no_yaml = run("pcl_greenseg", {kFixture, path("out.pcd"), "-transform",
                                               kLearn0Transform, "-grid", path("grid.pgm")});
  EXPECT_TRUE(failedWithOneErrorLine(no_yaml));
}

TEST_F(CostmapTools, TheRollingCostmapFollowsTheTrajectory) {
  segmentInto("labels", {"f0.pcd", "f1.pcd", "f2.pcd"});
  // The same frame seen from three poses 1 m apart along x: the map moves with the robot.
  std::ofstream(path("poses.txt")) << "# t x y z qx qy qz qw\n0.0 0 0 0 0 0 0 1\n"
                                      "0.1 1 0 0 0 0 0 1\n0.2 2 0 0 0 0 0 1\n";
  const ToolRun r =
      run("pcl_greenseg_costmap", {"-input_dir", path("labels"), "-trajectory", path("poses.txt"),
                                   "-output_dir", path("maps"), "-grid_size", "6", "-png"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(linesOf(r.out).size(), 3U) << r.out;
  std::string error;
  OccupancyGrid first, last;
  ASSERT_TRUE(loadMapServer(path("maps/f0.yaml"), first, error)) << error;
  ASSERT_TRUE(loadMapServer(path("maps/f2.yaml"), last, error)) << error;
  EXPECT_DOUBLE_EQ(first.origin_x, -3.0);
  EXPECT_DOUBLE_EQ(last.origin_x, -1.0);  // centred on the robot at x = 2
  EXPECT_GT(count(last, kCellOccupied), count(first, kCellOccupied));  // three sightings
  EXPECT_TRUE(fs::exists(path("maps/f2.png")));

  std::ofstream(path("short.txt")) << "0.0 0 0 0 0 0 0 1\n";
  EXPECT_TRUE(failedWithOneErrorLine(
      run("pcl_greenseg_costmap", {"-input_dir", path("labels"), "-trajectory", path("short.txt"),
                                   "-output_dir", path("maps2")})));
  EXPECT_TRUE(failedWithOneErrorLine(
      run("pcl_greenseg_costmap", {"-input_dir", path("labels"), "-trajectory", path("poses.txt"),
                                   "-output_dir", path("maps3"), "-grid_origin", "0,0"})));
  EXPECT_TRUE(failedWithOneErrorLine(
      run("pcl_greenseg_costmap", {"-input_dir", path("labels"), "-trajectory", path("poses.txt"),
                                   "-output_dir", path("maps4"), "-decay_time", "0"})));
}

TEST_F(CostmapTools, GridEvalOfTheTruthItselfCallsNothingFree) {
  segmentInto("labels", {"f0.pcd"});
  const ToolRun r = run("pcl_greenseg_grid_eval",
                        {"-truth_dir", path("labels"), "-compare", "self=" + path("labels")});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto lines = linesOf(r.out);
  ASSERT_EQ(lines.size(), 3U) << r.out;
  EXPECT_EQ(lines[2].rfind("| self | 1 | 1.0000 | 1.0000 | 0 | 0 | 0 |", 0), 0U) << lines[2];
  EXPECT_TRUE(failedWithOneErrorLine(
      run("pcl_greenseg_grid_eval", {"-truth_dir", path("labels"), "-compare", "self"})));
  EXPECT_TRUE(failedWithOneErrorLine(
      run("pcl_greenseg_grid_eval",
          {"-truth_dir", path("labels"), "-compare", "other=" + path("nowhere")})));
}

}  // namespace
}  // namespace pcl_greenseg::test
