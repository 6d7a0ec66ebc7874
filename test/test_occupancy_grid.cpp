// OccupancyGridBuilder, inflation, RollingCostmap, the map_server files and GridEvaluation
// on hand-built clouds and grids whose every cell is known.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/evaluation/grid_evaluation.h"
#include "pcl_greenseg/mapping/map_server_io.h"
#include "pcl_greenseg/mapping/occupancy_grid_builder.h"
#include "pcl_greenseg/mapping/rolling_costmap.h"
#include "temp_folder.h"

namespace pcl_greenseg {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZL>;

void addPoints(Cloud& cloud, double x, double y, double z, Label label, int count) {
  for (int k = 0; k < count; ++k) {
    pcl::PointXYZL p;
    p.x = static_cast<float>(x);
    p.y = static_cast<float>(y);
    p.z = static_cast<float>(z);
    p.label = toValue(label);
    cloud.push_back(p);
  }
}

/// A 1 m x 1 m grid of 0.1 m cells with its lower-left corner at (0, 0).
GridGeometry unitGeometry() {
  GridGeometry g;
  g.resolution = 0.1;
  g.size_x = g.size_y = 1.0;
  g.origin_x = g.origin_y = 0.0;
  return g;
}

OccupancyGrid build(const Cloud& cloud, const GridGeometry& geometry, double inflation = 0.0) {
  OccupancyGridBuilder<pcl::PointXYZL> builder;
  builder.setInputCloud(pcl::make_shared<Cloud>(cloud));
  builder.setGeometry(geometry);
  builder.setInflationRadius(inflation);
  OccupancyGrid grid;
  EXPECT_TRUE(builder.compute(grid));
  return grid;
}

TEST(OccupancyGridBuilder, EveryCellFollowsTheRule) {
  Cloud cloud;
  addPoints(cloud, 0.15, 0.15, 0.10, Label::kObstacle, 3);  // (1, 1): 3 obstacle -> occupied
  addPoints(cloud, 0.35, 0.15, 0.10, Label::kObstacle, 2);  // (3, 1): 2 obstacle + ground
  addPoints(cloud, 0.35, 0.15, 0.00, Label::kGround, 9);    //   -> unknown, not free
  addPoints(cloud, 0.55, 0.15, 0.00, Label::kGround, 1);    // (5, 1): ground only -> free
  addPoints(cloud, 0.75, 0.15, 1.00, Label::kAbove, 5);     // (7, 1): above -> unknown
  addPoints(cloud, 0.15, 0.55, 0.00, Label::kNoise, 5);     // (1, 5): noise -> unknown
  addPoints(cloud, 0.35, 0.55, 0.60, Label::kObstacle, 5);  // (3, 5): obstacle over H_robot
  addPoints(cloud, 0.35, 0.55, 0.00, Label::kGround, 1);    //   with ground -> free
  addPoints(cloud, 0.55, 0.55, 0.00, Label::kUnknown, 5);   // (5, 5): unlabelled -> unknown
  addPoints(cloud, 1.50, 0.55, 0.00, Label::kObstacle, 5);  // outside the grid: ignored
  const float nan = std::numeric_limits<float>::quiet_NaN();
  addPoints(cloud, nan, 0.55, 0.00, Label::kObstacle, 5);  // NaN: ignored
  const OccupancyGrid grid = build(cloud, unitGeometry());
  ASSERT_EQ(grid.width, 10U);
  ASSERT_EQ(grid.height, 10U);
  for (std::uint32_t row = 0; row < 10; ++row)
    for (std::uint32_t col = 0; col < 10; ++col) {
      std::int8_t expected = kCellUnknown;
      if (col == 1 && row == 1) expected = kCellOccupied;
      if ((col == 5 && row == 1) || (col == 3 && row == 5)) expected = kCellFree;
      EXPECT_EQ(grid.at(col, row), expected) << "cell " << col << ", " << row;
    }
}

TEST(OccupancyGridBuilder, ThePoseMovesPointsIntoTheGridFrameButHeightStaysBaseLink) {
  Cloud cloud;
  addPoints(cloud, 0.05, 0.05, 0.40, Label::kObstacle, 3);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() << 0.5, 0.3, 2.0;  // lifted 2 m: H_robot still tests z = 0.4
  OccupancyGridBuilder<pcl::PointXYZL> builder;
  builder.setInputCloud(pcl::make_shared<Cloud>(cloud));
  builder.setGeometry(unitGeometry());
  builder.setPose(pose);
  OccupancyGrid grid;
  ASSERT_TRUE(builder.compute(grid));
  for (std::uint32_t row = 0; row < 10; ++row)
    for (std::uint32_t col = 0; col < 10; ++col)
      EXPECT_EQ(grid.at(col, row), col == 5 && row == 3 ? kCellOccupied : kCellUnknown);
}

TEST(OccupancyGridBuilder, InflationFillsTheDiscOfTheRadius) {
  Cloud cloud;
  addPoints(cloud, 0.55, 0.55, 0.1, Label::kObstacle, 3);  // cell (5, 5)
  const OccupancyGrid grid = build(cloud, unitGeometry(), 0.2);
  std::size_t occupied = 0;
  for (std::uint32_t row = 0; row < 10; ++row)
    for (std::uint32_t col = 0; col < 10; ++col) {
      const int dc = static_cast<int>(col) - 5;
      const int dr = static_cast<int>(row) - 5;
      const bool inside = dc * dc + dr * dr <= 4;
      EXPECT_EQ(grid.at(col, row) == kCellOccupied, inside) << col << ", " << row;
      occupied += grid.at(col, row) == kCellOccupied;
    }
  EXPECT_EQ(occupied, 13U);  // centre, 4 at 1, 4 at 2, 4 diagonals
}

TEST(OccupancyGridBuilder, BadGeometryIsRefusedAndTheGridLeftAlone) {
  Cloud cloud;
  addPoints(cloud, 0.1, 0.1, 0.1, Label::kObstacle, 3);
  OccupancyGridBuilder<pcl::PointXYZL> builder;
  builder.setInputCloud(pcl::make_shared<Cloud>(cloud));
  OccupancyGrid grid;
  grid.width = 7;
  for (const double resolution : {0.0, -0.05, std::nan("")}) {
    GridGeometry g = unitGeometry();
    g.resolution = resolution;
    builder.setGeometry(g);
    EXPECT_NE(builder.validateSettings().find("resolution"), std::string::npos);
    EXPECT_FALSE(builder.compute(grid));
    EXPECT_EQ(grid.width, 7U);
  }
  GridGeometry huge = unitGeometry();
  huge.resolution = 0.0001;
  huge.size_x = huge.size_y = 10.0;  // 1e10 cells
  builder.setGeometry(huge);
  EXPECT_NE(builder.validateSettings().find("1e8"), std::string::npos);
  EXPECT_FALSE(builder.compute(grid));
  GridGeometry limit = unitGeometry();
  limit.resolution = 0.001;
  limit.size_x = limit.size_y = 10.0;  // exactly 1e8 cells: allowed
  EXPECT_EQ(validate(limit), "");
}

OccupancyGrid threeValueGrid() {
  OccupancyGrid grid = makeGrid(unitGeometry());
  grid.origin_x = -0.35;
  grid.origin_y = 1.1;
  for (std::size_t i = 0; i < grid.size(); ++i)
    grid.data[i] = i % 3 == 0 ? kCellOccupied : i % 3 == 1 ? kCellFree : kCellUnknown;
  return grid;
}

std::string bytesOf(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

class MapServerFiles : public test::TempFolderTest {};

TEST_F(MapServerFiles, LoadAndSaveAgainGivesTheSameBytes) {
  const OccupancyGrid grid = threeValueGrid();
  std::string error;
  ASSERT_TRUE(saveMapServer(path("a.yaml"), grid, error)) << error;
  OccupancyGrid loaded;
  ASSERT_TRUE(loadMapServer(path("a.yaml"), loaded, error)) << error;
  EXPECT_EQ(loaded.data, grid.data);
  EXPECT_EQ(loaded.origin_x, grid.origin_x);
  EXPECT_EQ(loaded.origin_y, grid.origin_y);
  EXPECT_EQ(loaded.resolution, grid.resolution);
  ASSERT_TRUE(saveMapServer(path("b.yaml"), loaded, error)) << error;
  EXPECT_EQ(bytesOf(path("a.pgm")), bytesOf(path("b.pgm")));
  std::string a_yaml = bytesOf(path("a.yaml"));
  const std::string b_yaml = bytesOf(path("b.yaml"));
  a_yaml.replace(a_yaml.find("a.pgm"), 5, "b.pgm");  // each names its own image
  EXPECT_EQ(a_yaml, b_yaml);
}

TEST_F(MapServerFiles, ThePgmIsMapSaversLayout) {
  OccupancyGrid grid = makeGrid(unitGeometry());
  grid.data[0] = kCellOccupied;            // cell (0, 0): bottom-left of the image
  grid.data[grid.size() - 1] = kCellFree;  // cell (9, 9): top-right
  const std::string pgm = formatMapServerPgm(grid);
  const std::string header = "P5\n# CREATOR: pcl_greenseg 0.1 m/pix\n10 10\n255\n";
  ASSERT_EQ(pgm.substr(0, header.size()), header);
  const std::string raster = pgm.substr(header.size());
  ASSERT_EQ(raster.size(), 100U);
  EXPECT_EQ(static_cast<unsigned char>(raster[90]), 0);    // first pixel of the last row
  EXPECT_EQ(static_cast<unsigned char>(raster[9]), 254);   // last pixel of the first row
  EXPECT_EQ(static_cast<unsigned char>(raster[50]), 205);  // unknown
  EXPECT_EQ(formatMapServerYaml(grid, "m.pgm"),
            "image: m.pgm\nmode: trinary\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
}

TEST_F(MapServerFiles, BadFilesGetOneLineErrors) {
  std::string error;
  OccupancyGrid grid;
  grid.width = 3;
  EXPECT_FALSE(loadMapServer(path("missing.yaml"), grid, error));
  const std::string good_pgm = formatMapServerPgm(threeValueGrid());
  writeFile("m.pgm", good_pgm);
  const std::string good =
      "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"image: m.pgm\nresolution: 0.1\n", "needs image"},
      {good + "mode: scale\n", "trinary only"},
      {"image: m.pgm\nresolution: 0.1\norigin: [0, 0, 1.5]\noccupied_thresh: 0.65\n"
       "free_thresh: 0.196\n",
       "rotated"},
      {"image: m.pgm\nresolution: 0\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
       "free_thresh: 0.196\n",
       "resolution"},
      {"image: nothing.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
       "free_thresh: 0.196\n",
       "nothing.pgm"},
      {"image: [m.pgm\n", ""},
  };
  for (const auto& [yaml, expected] : cases) {
    writeFile("m.yaml", yaml);
    error.clear();
    EXPECT_FALSE(loadMapServer(path("m.yaml"), grid, error)) << yaml;
    EXPECT_NE(error.find(expected), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    EXPECT_EQ(grid.width, 3U);
  }
  writeFile("m.yaml", good);
  writeFile("m.pgm", good_pgm.substr(0, good_pgm.size() - 1));  // truncated raster
  EXPECT_FALSE(loadMapServer(path("m.yaml"), grid, error));
  EXPECT_NE(error.find("raster"), std::string::npos) << error;
  writeFile("m.pgm", "P2\n10 10\n255\n");
  EXPECT_FALSE(loadMapServer(path("m.yaml"), grid, error));
  EXPECT_NE(error.find("P5"), std::string::npos) << error;
  writeFile("m.pgm", good_pgm);
  EXPECT_TRUE(loadMapServer(path("m.yaml"), grid, error)) << error;
  EXPECT_FALSE(saveMapServer(path("m.txt"), grid, error));
}

/// One observation of a 1 m window around the robot at (x, 0): `col` occupied, `free_col`
/// free (columns of the window), the rest unknown.
OccupancyGrid observe(const RollingCostmap& map, double x, int occupied_col, int free_col) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation().x() = x;
  OccupancyGrid grid = makeGrid(map.windowAround(pose));
  for (std::uint32_t row = 0; row < grid.height; ++row) {
    if (occupied_col >= 0) grid.data[row * grid.width + occupied_col] = kCellOccupied;
    if (free_col >= 0) grid.data[row * grid.width + free_col] = kCellFree;
  }
  return grid;
}

RollingCostmapSettings smallWindow() {
  RollingCostmapSettings s;
  s.resolution = 0.1;
  s.size = 1.0;
  return s;
}

TEST(RollingCostmap, AnObstacleThatMovesAwayClears) {
  RollingCostmap map(smallWindow());
  std::string error;
  double t = 0.0;
  for (int k = 0; k < 10; ++k, t += 0.1)
    ASSERT_TRUE(map.integrate(observe(map, 0, 2, -1), t, error));
  EXPECT_EQ(map.grid().at(2, 0), kCellOccupied);
  // The cell is now seen free every frame: occupied, then unknown, then free.
  int frames_to_clear = 0;
  while (map.grid().at(2, 0) != kCellFree && frames_to_clear < 100) {
    ASSERT_TRUE(map.integrate(observe(map, 0, -1, 2), t, error));
    t += 0.1;
    ++frames_to_clear;
  }
  EXPECT_GT(frames_to_clear, 3);
  EXPECT_LT(frames_to_clear, 20);
  // Unseen cells stay unknown; one occupied observation marks at once.
  EXPECT_EQ(map.grid().at(7, 0), kCellUnknown);
  ASSERT_TRUE(map.integrate(observe(map, 0, 7, -1), t, error));
  EXPECT_EQ(map.grid().at(7, 0), kCellOccupied);
}

TEST(RollingCostmap, EvidenceDecaysToUnknownWithoutFrames) {
  RollingCostmap map(smallWindow());
  std::string error;
  ASSERT_TRUE(map.integrate(observe(map, 0, 4, -1), 0.0, error));
  ASSERT_TRUE(map.integrate(observe(map, 0, 4, -1), 0.1, error));
  EXPECT_EQ(map.grid().at(4, 3), kCellOccupied);
  ASSERT_TRUE(map.integrate(observe(map, 0, -1, -1), 10.0, error));  // 10 s later, nothing seen
  EXPECT_EQ(map.grid().at(4, 3), kCellUnknown);
}

TEST(RollingCostmap, ACellKeepsItsEvidenceWhenTheWindowMoves) {
  RollingCostmap map(smallWindow());
  std::string error;
  // Window around x = 0 spans [-0.5, 0.5): column 7 is world x in [0.2, 0.3).
  ASSERT_TRUE(map.integrate(observe(map, 0.0, 7, -1), 0.0, error));
  // The robot moves 0.3 m: the same world cell is now column 4.
  ASSERT_TRUE(map.integrate(observe(map, 0.3, -1, -1), 0.1, error));
  const OccupancyGrid grid = map.grid();
  EXPECT_DOUBLE_EQ(grid.origin_x, -0.2);
  for (std::uint32_t col = 0; col < grid.width; ++col)
    EXPECT_EQ(grid.at(col, 5), col == 4 ? kCellOccupied : kCellUnknown) << col;
}

TEST(RollingCostmap, RefusesForeignWindowsAndTimeGoingBack) {
  RollingCostmap map(smallWindow());
  std::string error;
  EXPECT_EQ(map.grid().size(), 0U);  // nothing integrated yet
  EXPECT_EQ(map.grid().width, 0U);
  OccupancyGrid short_data = observe(map, 0.0, 1, -1);
  short_data.data.pop_back();  // width x height cells claimed, one missing
  EXPECT_FALSE(map.integrate(short_data, 0.0, error));
  OccupancyGrid other = observe(map, 0.0, 1, -1);
  other.origin_x += 0.05;  // half a cell off the world's cells
  EXPECT_FALSE(map.integrate(other, 0.0, error));
  EXPECT_NE(error.find("windowAround"), std::string::npos);
  ASSERT_TRUE(map.integrate(observe(map, 0.0, 1, -1), 1.0, error));
  EXPECT_FALSE(map.integrate(observe(map, 0.0, 1, -1), 0.5, error));
  EXPECT_NE(error.find("timestamps"), std::string::npos);
  RollingCostmapSettings bad = smallWindow();
  bad.decay_time = 0.0;
  EXPECT_NE(validate(bad).find("decay_time"), std::string::npos);
  bad = smallWindow();
  bad.resolution = 0.0;
  EXPECT_NE(validate(bad).find("resolution"), std::string::npos);
}

TEST(GridEvaluation, CountsTheCellsARobotWouldDriveInto) {
  GridGeometry g = unitGeometry();
  g.resolution = 1.0;
  g.size_x = g.size_y = 8.0;
  g.origin_x = g.origin_y = -4.0;  // robot at the centre; cell centres at +-0.5, +-1.5, ...
  OccupancyGrid truth = makeGrid(g);
  OccupancyGrid predicted = makeGrid(g);
  auto cell = [&](OccupancyGrid& grid, int col, int row) -> std::int8_t& {
    return grid.data[static_cast<std::size_t>(row) * grid.width + col];
  };
  cell(truth, 4, 4) = kCellOccupied;      // centre (0.5, 0.5): 0.71 m
  cell(truth, 5, 4) = kCellOccupied;      // (1.5, 0.5): 1.58 m
  cell(truth, 6, 4) = kCellOccupied;      // (2.5, 0.5): 2.55 m
  cell(truth, 7, 7) = kCellOccupied;      // (3.5, 3.5): 4.95 m
  cell(predicted, 4, 4) = kCellFree;      // called free at 0.71 m
  cell(predicted, 5, 4) = kCellOccupied;  // found
  cell(predicted, 6, 4) = kCellFree;      // called free at 2.55 m
  cell(predicted, 7, 7) = kCellUnknown;   // missed but not called free
  cell(predicted, 0, 0) = kCellOccupied;  // a false alarm
  GridEvaluation evaluation;
  std::string error;
  ASSERT_TRUE(evaluation.add(predicted, truth, 0.0, 0.0, error));
  EXPECT_EQ(evaluation.truthOccupied(), 4U);
  EXPECT_EQ(evaluation.predictedOccupied(), 2U);
  EXPECT_DOUBLE_EQ(evaluation.occupiedRecall(), 0.25);
  EXPECT_DOUBLE_EQ(evaluation.occupiedPrecision(), 0.5);
  EXPECT_EQ(evaluation.calledFree(0), 1U);
  EXPECT_EQ(evaluation.calledFree(1), 1U);
  EXPECT_EQ(evaluation.calledFree(2), 2U);
  EXPECT_EQ(evaluation.truthOccupiedWithin(0), 1U);
  EXPECT_EQ(evaluation.truthOccupiedWithin(1), 2U);
  EXPECT_EQ(evaluation.truthOccupiedWithin(2), 3U);
  predicted.origin_x = 0.0;
  EXPECT_FALSE(evaluation.add(predicted, truth, 0.0, 0.0, error));
  EXPECT_EQ(evaluation.frames(), 1U);
}

}  // namespace
}  // namespace pcl_greenseg
