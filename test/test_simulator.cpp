// The greenhouse D435 simulator: geometry against hand computation, exact labels on built
// scenes, artefacts where they must be, reproducible files, the tool and the pipeline on a
// simulated frame.

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>
#include <pcl/conversions.h>

#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "pcl_greenseg/sim/d435_model.h"
#include "pcl_greenseg/sim/greenhouse_builder.h"
#include "pcl_greenseg/sim/scene_io.h"
#include "pcl_greenseg/sim/simulation.h"

namespace fs = std::filesystem;
namespace gs = pcl_greenseg;
namespace sim = pcl_greenseg::sim;

namespace {

/// A level floor z = 0 and nothing else: no relief, slope, noise, artefact, dropout or tilt.
sim::SceneDescription cleanFlatScene() {
  sim::SceneDescription s;
  s.greenhouse = false;
  s.slope_x = s.slope_y = 0.0;
  for (auto& m : s.materials) m = sim::MaterialModel{0.0, 0.2, 0.0, 0.0};
  for (auto& e : s.elements) e.dropout = 0.0;
  s.depth_noise = false;
  s.artefacts = false;
  s.stereo_shadow = false;
  s.edge_dropout = 0.0;
  s.roll_amplitude = s.pitch_amplitude = 0.0;
  return s;
}

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("pcl_greenseg_sim_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string quote(const std::string& s) { return "'" + s + "'"; }

struct ToolRun {
  int status = -1;
  std::string out, err;
};

ToolRun runTool(const std::string& tool, const std::vector<std::string>& args,
                const fs::path& dir) {
  std::string command = quote(std::string(PCL_GREENSEG_TOOLS_DIR) + "/" + tool);
  for (const std::string& a : args) command += " " + quote(a);
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  command += " > " + quote(out.string()) + " 2> " + quote(err.string());
  ToolRun r;
  const int raw = std::system(command.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = readFile(out);
  r.err = readFile(err);
  return r;
}

/// TUM lines of a trajectory file: timestamp, pose.
std::vector<std::pair<double, Eigen::Isometry3d>> readTum(const fs::path& path) {
  std::vector<std::pair<double, Eigen::Isometry3d>> poses;
  std::istringstream lines(readFile(path));
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    double t, x, y, z, qx, qy, qz, qw;
    in >> t >> x >> y >> z >> qx >> qy >> qz >> qw;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    pose.translation() = Eigen::Vector3d(x, y, z);
    poses.emplace_back(t, pose);
  }
  return poses;
}

gs::PCDCloud loadFrame(const fs::path& path) {
  gs::PCDCloud pcd;
  std::string error;
  EXPECT_TRUE(gs::loadPCD(path.string(), pcd, error)) << error;
  return pcd;
}

/// x y z label of a loaded simulator frame.
pcl::PointCloud<pcl::PointXYZL> toCloud(const gs::PCDCloud& pcd) {
  pcl::PointCloud<pcl::PointXYZL> cloud;
  pcl::fromPCLPointCloud2(pcd.blob, cloud);
  return cloud;
}

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

}  // namespace

TEST(Simulator, FlatFloorGivesTheAnalyticDepthOfEveryPixel) {
  const sim::SceneDescription scene = cleanFlatScene();
  sim::SimulationOptions options;  // corridor: base_link at (-2, 0, 0), heading +x, level
  const sim::Simulation simulation(scene, options);
  pcl::PointCloud<pcl::PointXYZL> cloud;
  simulation.renderFrame(0, cloud);
  ASSERT_EQ(cloud.width, 848U);
  ASSERT_EQ(cloud.height, 480U);

  // By hand: the mount of the paper, 0.5 m above the floor, 30 degrees down.
  const Eigen::Matrix3d r = gs::fromXyzRpy(0.4, 0.0, 0.5, 0.0, 30.0, 0.0).linear();
  const double fx = 426.0, cx = 424.7, cy = 238.7;
  std::size_t floor_pixels = 0;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 848; ++u) {
      const Eigen::Vector3d ray((u - cx) / fx, (v - cy) / fx, 1.0);
      const double down = -(r * ray).z();  // metres of descent per metre of optical depth
      const double depth = down > 0.0 ? 0.5 / down : kNan;
      const pcl::PointXYZL& p = cloud.at(u, v);
      if (!(depth >= 0.2 && depth <= 10.0)) {
        ASSERT_TRUE(std::isnan(p.z)) << u << "," << v;
        ASSERT_EQ(p.label, 0U);
        continue;
      }
      ++floor_pixels;
      ASSERT_NEAR(p.z, depth, 1e-4) << u << "," << v;
      ASSERT_NEAR(p.x, ray.x() * depth, 1e-4);
      ASSERT_NEAR(p.y, ray.y() * depth, 1e-4);
      ASSERT_EQ(p.label, 1U) << u << "," << v;
    }
  }
  // The rows near the top look at the floor beyond 10 m or above the horizon.
  EXPECT_GT(floor_pixels, 300000U);
  EXPECT_LT(floor_pixels, 848U * 480U);
}

TEST(Simulator, QuarterResolutionPixelsLookAlongTheRaysOfTheFullStream) {
  // 424x240 is 848x480 halved: pixel (u, v) covers full-stream pixels 2u..2u+1, 2v..2v+1, so
  // its ray is the one through their common corner (2u + 0.5, 2v + 0.5).
  const gs::CameraIntrinsics full =
      sim::D435Model::intrinsics(sim::D435Model::Resolution::k848x480);
  const gs::CameraIntrinsics half =
      sim::D435Model::intrinsics(sim::D435Model::Resolution::k424x240);
  ASSERT_EQ(half.width, 424U);
  ASSERT_EQ(half.height, 240U);
  for (const auto& [u, v] : {std::pair{0, 0}, std::pair{423, 239}, std::pair{211, 119}}) {
    EXPECT_NEAR((u - half.cx) / half.fx, (2 * u + 0.5 - full.cx) / full.fx, 1e-12);
    EXPECT_NEAR((v - half.cy) / half.fy, (2 * v + 0.5 - full.cy) / full.fy, 1e-12);
  }
  sim::D435Model::Resolution parsed = sim::D435Model::Resolution::k848x480;
  ASSERT_TRUE(sim::D435Model::parseResolution("424x240", parsed));
  EXPECT_EQ(sim::D435Model::toString(parsed), "424x240");
  EXPECT_FALSE(sim::D435Model::parseResolution("424x241", parsed));

  sim::SimulationOptions options;
  options.resolution = parsed;
  const sim::Simulation simulation(cleanFlatScene(), options);
  pcl::PointCloud<pcl::PointXYZL> cloud;
  simulation.renderFrame(0, cloud);
  EXPECT_EQ(cloud.width, 424U);
  EXPECT_EQ(cloud.height, 240U);
}

TEST(Simulator, LabelsAreExactOnABuiltScene) {
  sim::SceneDescription scene = cleanFlatScene();
  scene.mount = {0.4, 0.0, 0.5, 0.0, 5.0, 0.0};  // nearly level: the bar above is in view
  // base_link starts at (-2, 0): a box (obstacle), a post through 0.5 m (obstacle below,
  // above over it) and an overhanging bar at 0.6-0.7 m (above).
  scene.extra_boxes = {{-0.8, -0.25, 0.0, -0.5, 0.25, 0.3},
                       {-0.9, 0.5, 0.0, -0.8, 0.6, 1.0},
                       {0.0, -3.0, 0.6, 0.1, 3.0, 0.7}};
  sim::SimulationOptions options;
  options.resolution = sim::D435Model::Resolution::k640x480;
  const sim::Simulation simulation(scene, options);
  pcl::PointCloud<pcl::PointXYZL> cloud;
  simulation.renderFrame(0, cloud);

  // Independent ray cast in double: the floor and three slab tests.
  const Eigen::Isometry3d camera = simulation.cameraPose(0);
  EXPECT_NEAR(camera.translation().x(), -1.6, 1e-12);
  const gs::CameraIntrinsics k = sim::D435Model::intrinsics(options.resolution);
  std::array<std::size_t, 5> counts{};
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      const Eigen::Vector3d o = camera.translation(), d = camera.linear() * ray;
      double best = d.z() < 0.0 ? -o.z() / d.z() : kNan;
      int which = std::isnan(best) ? -2 : -1;
      for (int b = 0; b < 3; ++b) {
        const auto& box = scene.extra_boxes[b];
        double t0 = 0.0, t1 = 1e9;
        for (int a = 0; a < 3; ++a) {
          double ta = (box[a] - o[a]) / d[a], tb = (box[a + 3] - o[a]) / d[a];
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta);
          t1 = std::min(t1, tb);
        }
        if (t0 <= t1 && (std::isnan(best) || t0 < best)) {
          best = t0;
          which = b;
        }
      }
      const pcl::PointXYZL& p = cloud.at(u, v);
      if (which == -2 || best > 10.0 || best < 0.2) {
        ASSERT_EQ(p.label, 0U) << u << "," << v;
        ASSERT_TRUE(std::isnan(p.z));
        continue;
      }
      const double z_world = o.z() + best * d.z();
      const std::uint32_t expected = which == -1 ? 1U : z_world <= 0.5 ? 2U : 3U;
      ASSERT_EQ(p.label, expected) << u << "," << v << " element " << which;
      ASSERT_NEAR(p.z, best, 1e-4) << u << "," << v;
      ++counts[expected];
    }
  }
  // Every class is really there: the test would pass on an empty frame otherwise.
  EXPECT_GT(counts[1], 100000U);
  EXPECT_GT(counts[2], 5000U);
  EXPECT_GT(counts[3], 1000U);
}

TEST(Simulator, HoseTruthFollowsItsClassRule) {
  // A hose is 2.5 cm high: auto calls it obstacle (below H_robot), ground when told.
  sim::SceneDescription scene = cleanFlatScene();
  scene.greenhouse = true;
  scene.aisles_per_side = 1;
  scene.foliage_porosity = 0.0;
  const sim::World obstacle_world = sim::buildWorld(scene);
  scene.elements[static_cast<int>(sim::ElementClass::kHose)].truth = sim::TruthRule::kGround;
  const sim::World ground_world = sim::buildWorld(scene);
  std::size_t hoses = 0;
  for (const sim::Primitive& p : obstacle_world.primitives()) {
    if (p.element != sim::ElementClass::kHose) continue;
    ++hoses;
    const Eigen::Vector3d top = 0.5 * (p.a + p.b) + Eigen::Vector3d(0, 0, p.radius);
    EXPECT_EQ(obstacle_world.truthOf(p, top), gs::Label::kObstacle);
    EXPECT_EQ(ground_world.truthOf(p, top), gs::Label::kGround);
  }
  EXPECT_EQ(hoses, 8U);  // two per row, two rows per side, two sides
}

TEST(Simulator, GhostsLieBelowTheFloorAndAreNoise) {
  sim::SceneDescription scene;  // the default greenhouse: sloped, rough, tilting robot
  scene.ghost_patches = 20.0;
  scene.flying_rate = 0.0;  // every noise point below is then a ghost
  scene.flare_patches = 0.0;
  scene.saturation_patches = 0.0;  // blind spots would erase some ghosts after counting
  const sim::World world = sim::buildWorld(scene);
  for (auto trajectory : {sim::Trajectory::Kind::kCorridor, sim::Trajectory::Kind::kRows}) {
    sim::SimulationOptions options;
    options.trajectory = trajectory;
    const sim::Simulation simulation(scene, options);
    std::size_t ghosts = 0;
    for (std::size_t frame : {0U, 7U}) {
      pcl::PointCloud<pcl::PointXYZL> cloud;
      sim::FrameStats stats;
      simulation.renderFrame(frame, cloud, &stats);
      const Eigen::Isometry3d camera = simulation.cameraPose(frame);
      std::size_t noise = 0;
      for (const pcl::PointXYZL& p : cloud) {
        if (p.label != 4U) continue;
        ++noise;
        const Eigen::Vector3d q = camera * p.getVector3fMap().cast<double>();
        ASSERT_LT(q.z(), simulation.world().terrain().height(q.x(), q.y()));
      }
      EXPECT_EQ(noise, stats.ghosts);
      ghosts += noise;
    }
    EXPECT_GT(ghosts, 1000U);
  }
}

TEST(Simulator, ArtefactsFollowTheSolarScenario) {
  // Table 1 and the mapping of solar_scenario.h.
  const Eigen::Vector3d east(1, 0, 0);
  const auto at8 = sim::SolarScenario::fromHour(8)->strength(east);
  const auto at14 = sim::SolarScenario::fromHour(14)->strength(east);
  EXPECT_FALSE(sim::SolarScenario::fromHour(9));
  EXPECT_NEAR(at8.cover, 0.5, 1e-12);
  EXPECT_NEAR(at14.cover, std::sin(60.0 * M_PI / 180.0), 1e-12);
  EXPECT_GT(at8.flare, at14.flare);  // low sun ahead (az 98) against high sun behind (az 195)
  EXPECT_GT(at8.halo, at14.halo);
  EXPECT_NEAR(at14.halo, 0.25, 1e-12);  // az 195 is behind a camera looking east
}

TEST(Simulator, SameSeedSameFilesOtherSeedOtherNoise) {
  sim::SceneDescription scene;
  scene.north_length = scene.south_length = 4.0;  // small world: quick to build
  scene.aisles_per_side = 2;
  sim::SimulationOptions options;
  options.frames = 2;
  options.resolution = sim::D435Model::Resolution::k640x480;
  options.seed = 5;
  TempDir a, b, c;
  std::string error;
  ASSERT_TRUE(sim::Simulation(scene, options).run(a.path().string(), error)) << error;
  ASSERT_TRUE(sim::Simulation(scene, options).run(b.path().string(), error)) << error;
  options.seed = 6;
  ASSERT_TRUE(sim::Simulation(scene, options).run(c.path().string(), error)) << error;
  for (const char* name :
       {"frame_000000.pcd", "frame_000001.pcd", "trajectory.txt", "base_trajectory.txt",
        "intrinsics.json", "extrinsics.yaml", "scene.yaml"})
    EXPECT_EQ(readFile(a.path() / name), readFile(b.path() / name)) << name;
  EXPECT_NE(readFile(a.path() / "frame_000000.pcd"), readFile(c.path() / "frame_000000.pcd"));
  EXPECT_NE(readFile(a.path() / "trajectory.txt"), readFile(c.path() / "trajectory.txt"));
  // The geometry does not follow -seed: the same world, the same truth where both are valid
  // except where the noise of one of them made a point noise.
  const auto fa = toCloud(loadFrame(a.path() / "frame_000000.pcd"));
  const auto fc = toCloud(loadFrame(c.path() / "frame_000000.pcd"));
  EXPECT_EQ(fa.width, 640U);
  EXPECT_TRUE(fa.isOrganized());
  std::size_t both = 0, differ = 0;
  for (std::size_t i = 0; i < fa.size(); ++i) {
    if (fa[i].label == 0 || fc[i].label == 0 || fa[i].label == 4 || fc[i].label == 4) continue;
    ++both;
    differ += fa[i].z != fc[i].z;
  }
  EXPECT_GT(both, 200000U);
  EXPECT_GT(differ, both / 2);  // the depth noise differs
}

TEST(SceneIo, RoundTripsEveryKey) {
  sim::SceneDescription scene;
  scene.aisle_materials = {sim::Material::kGravel, sim::Material::kConcrete};
  scene.extra_boxes = {{0.0, 1.0, 0.0, 0.5, 1.5, 0.25}};
  scene.elements[static_cast<int>(sim::ElementClass::kHose)].truth = sim::TruthRule::kGround;
  scene.materials[2].roughness = 0.0125;
  scene.mount = {0.3, 0.1, 0.6, 1.0, 25.0, -2.0};
  scene.layout_seed = 77;
  scene.greenhouse = false;
  std::string error;
  sim::SceneDescription back;
  ASSERT_TRUE(sim::parseScene(sim::toYaml(scene), back, error)) << error;
  EXPECT_EQ(sim::toYaml(back), sim::toYaml(scene));
  EXPECT_EQ(back.aisle_materials.size(), 2U);
  EXPECT_EQ(back.extra_boxes.size(), 1U);
  EXPECT_EQ(back.elements[3].truth, sim::TruthRule::kGround);
  EXPECT_EQ(back.materials[2].roughness, 0.0125);
  EXPECT_EQ(back.layout_seed, 77U);
  EXPECT_FALSE(back.greenhouse);
  EXPECT_EQ(back.mount[4], 25.0);
}

TEST(SceneIo, ShippedDefaultSceneIsTheDefault) {
  const fs::path file =
      fs::path(PCL_GREENSEG_TEST_DATA_DIR) / ".." / "config" / "greenhouse_default.yaml";
  EXPECT_EQ(readFile(file), sim::toYaml(sim::SceneDescription()))
      << "regenerate with pcl_greenseg_simulate -write_scene config/greenhouse_default.yaml";
}

TEST(SceneIo, BadKeysAndValuesGiveOneLineNamingThem) {
  sim::SceneDescription scene;
  std::string error;
  EXPECT_FALSE(sim::parseScene("corridor_width: 2.5\nhose_truht: obstacle\n", scene, error));
  EXPECT_NE(error.find("'hose_truht' (line 2)"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos);
  EXPECT_EQ(scene.corridor_width, 2.0);  // nothing is taken from a rejected file

  const std::pair<const char*, const char*> bad[] = {
      {"hose_truth: maybe\n", "'hose_truth' (line 1)"},
      {"\n\nfoliage_porosity: 1.5\n", "'foliage_porosity' (line 3)"},
      {"aisle_materials: [sand, mud]\n", "'mud'"},
      {"extra_boxes: [0, 0, 0, 1, 1]\n", "'extra_boxes' (line 1)"},
      {"mount: [0.4, 0, 0.5]\n", "'mount' (line 1)"},
      {"artefacts: yes please\n", "'artefacts' (line 1)"},
      {"aisles_per_side: 2.5\n", "'aisles_per_side' (line 1)"},
  };
  for (const auto& [yaml, expected] : bad) {
    EXPECT_FALSE(sim::parseScene(yaml, scene, error)) << yaml;
    EXPECT_NE(error.find(expected), std::string::npos) << yaml << " -> " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
}

TEST(Trajectory, CorridorMovesATenthOfAMetrePerFrame) {
  sim::SceneDescription scene = cleanFlatScene();
  const sim::Simulation simulation(scene, sim::SimulationOptions());
  for (std::size_t i = 0; i < 30; ++i) {
    const Eigen::Vector3d a = simulation.basePose(i).translation();
    const Eigen::Vector3d b = simulation.basePose(i + 1).translation();
    EXPECT_NEAR((b - a).norm(), 0.1, 1e-9);
    EXPECT_NEAR(b.x() - a.x(), 0.1, 1e-9);
  }
}

TEST(Trajectory, RowsGoHalfAMetrePerSecondAndTurnRotatesInPlace) {
  sim::SceneDescription scene;
  scene.roll_amplitude = scene.pitch_amplitude = 0.0;
  const sim::World world = sim::buildWorld(scene);
  const sim::Trajectory rows(scene, world.terrain(), sim::Trajectory::Kind::kRows, 1);
  EXPECT_NEAR((rows.planar(1.0) - rows.planar(0.0)).head<2>().norm(), 0.5, 1e-9);
  const sim::Trajectory turn(scene, world.terrain(), sim::Trajectory::Kind::kTurn, 1);
  // 2 m at 0.5 m/s, then 180 degrees at 30 deg/s: t in [4, 10] s turns on the spot.
  const Eigen::Vector3d start = turn.planar(4.0), end = turn.planar(10.0);
  for (double t = 4.0; t <= 10.0; t += 0.1) {
    const Eigen::Vector3d p = turn.planar(t);
    EXPECT_NEAR((p - start).head<2>().norm(), 0.0, 1e-9) << t;
    EXPECT_NEAR((turn.basePose(t).translation() - turn.basePose(4.0).translation()).norm(), 0.0,
                1e-9);
  }
  EXPECT_NEAR(end.z() - start.z(), M_PI, 1e-9);
  EXPECT_GT((turn.planar(11.0) - end).head<2>().norm(), 0.4);  // and drives back
  const sim::Trajectory change(scene, world.terrain(), sim::Trajectory::Kind::kChange, 1);
  const double y0 = change.planar(0.0).y();
  EXPECT_NEAR(change.planar(y0 / 0.5).y(), 0.0, 1e-9);  // reaches the corridor centre line
}

TEST(Trajectory, WrittenPosesAgreeWithTheExtrinsics) {
  sim::SceneDescription scene;
  scene.north_length = 6.0;
  scene.south_length = 4.0;
  scene.aisles_per_side = 2;
  sim::SimulationOptions options;
  options.trajectory = sim::Trajectory::Kind::kTurn;
  options.frames = 3;
  options.start_time = 5.0;
  options.resolution = sim::D435Model::Resolution::k640x480;
  TempDir dir;
  std::string error;
  ASSERT_TRUE(sim::Simulation(scene, options).run(dir.path().string(), error)) << error;
  gs::Extrinsics mount;
  ASSERT_TRUE(gs::loadExtrinsicsFile((dir.path() / "extrinsics.yaml").string(), mount, error));
  EXPECT_TRUE(mount.isApprox(gs::fromXyzRpy(0.4, 0, 0.5, 0, 30, 0), 1e-12));
  const auto camera = readTum(dir.path() / "trajectory.txt");
  const auto base = readTum(dir.path() / "base_trajectory.txt");
  ASSERT_EQ(camera.size(), 3U);
  ASSERT_EQ(base.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(camera[i].first, 5.0 + 0.1 * i);
    EXPECT_DOUBLE_EQ(base[i].first, camera[i].first);
    const Eigen::Isometry3d expected = base[i].second * mount;
    EXPECT_LT((expected.translation() - camera[i].second.translation()).norm(), 1e-6);
    EXPECT_LT((expected.linear() - camera[i].second.linear()).cwiseAbs().maxCoeff(), 1e-6);
    // base_link stands on the floor, tilted by a little roll and pitch only
    const Eigen::Vector3d p = base[i].second.translation();
    EXPECT_NEAR(p.z(), scene.slope_x * p.x() + scene.slope_y * p.y(), 1e-6);
    const double tilt = std::acos(base[i].second.linear().col(2).z()) * 180.0 / M_PI;
    EXPECT_GT(tilt, 0.0);
    EXPECT_LT(tilt, 3.0);
  }
  EXPECT_TRUE(fs::exists(dir.path() / "intrinsics.json"));
  EXPECT_TRUE(fs::exists(dir.path() / "scene.yaml"));
}

TEST(SimulateTool, WritesAFolderAndRejectsBadOptionsInOneLine) {
  TempDir dir;
  const fs::path scene = dir.path() / "small.yaml";
  {
    std::ofstream out(scene);
    out << "north_length: 5\nsouth_length: 3\naisles_per_side: 2\n";
  }
  const fs::path out = dir.path() / "out";
  const ToolRun ok =
      runTool("pcl_greenseg_simulate",
              {"-trajectory", "rows", "-solar", "8", "-frames", "2", "-seed", "3", "-scene",
               scene.string(), "-resolution", "640x480", "-output_dir", out.string()},
              dir.path());
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_TRUE(fs::exists(out / "frame_000001.pcd"));
  EXPECT_FALSE(fs::exists(out / "frame_000002.pcd"));
  EXPECT_EQ(toCloud(loadFrame(out / "frame_000000.pcd")).width, 640U);
  sim::SceneDescription written;
  std::string error;
  ASSERT_TRUE(sim::loadScene((out / "scene.yaml").string(), written, error)) << error;
  EXPECT_EQ(written.north_length, 5.0);

  const std::vector<std::vector<std::string>> bad = {
      {"-solar", "9", "-output_dir", out.string()},
      {"-trajectory", "spiral", "-output_dir", out.string()},
      {"-frames", "0", "-output_dir", out.string()},
      {"-resolution", "1280x720", "-output_dir", out.string()},
      {"-frames", "2"},
      {"-scene", (dir.path() / "missing.yaml").string(), "-output_dir", out.string()},
      {"-solr", "8", "-output_dir", out.string()},
  };
  for (const auto& args : bad) {
    const ToolRun r = runTool("pcl_greenseg_simulate", args, dir.path());
    EXPECT_EQ(r.status, 1) << args[0];
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("pcl_greenseg_simulate: error: ", 0), 0U) << r.err;
  }
  const fs::path yaml = dir.path() / "default.yaml";
  ASSERT_EQ(runTool("pcl_greenseg_simulate", {"-write_scene", yaml.string()}, dir.path()).status,
            0);
  EXPECT_EQ(readFile(yaml), sim::toYaml(sim::SceneDescription()));
}

TEST(SimulateTool, GreenSegFindsTheTrueFloorOfASimulatedCorridorFrame) {
  TempDir dir;
  const fs::path out = dir.path() / "corridor";
  ASSERT_EQ(runTool("pcl_greenseg_simulate",
                    {"-trajectory", "corridor", "-solar", "12", "-frames", "6", "-output_dir",
                     out.string()},
                    dir.path())
                .status,
            0);
  const ToolRun r = runTool("pcl_greenseg",
                            {(out / "frame_000005.pcd").string(), (dir.path() / "seg.pcd").string(),
                             "-extrinsics_file", (out / "extrinsics.yaml").string(), "-json"},
                            dir.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::size_t at = r.out.find("\"coefficients\":[");
  ASSERT_NE(at, std::string::npos) << r.out;
  std::istringstream numbers(r.out.substr(at + 16));
  Eigen::Vector3d n;
  char comma;
  numbers >> n.x() >> comma >> n.y() >> comma >> n.z();
  // The true floor in base_link: the slope plane's normal seen from the tilted base.
  const auto base = readTum(out / "base_trajectory.txt");
  ASSERT_EQ(base.size(), 6U);
  const Eigen::Vector3d up_world = Eigen::Vector3d(-0.005, -0.01, 1.0).normalized();
  const Eigen::Vector3d up_base = base[5].second.linear().transpose() * up_world;
  const double angle = std::acos(std::min(1.0, std::abs(n.normalized().dot(up_base)))) * 180 / M_PI;
  EXPECT_LT(angle, 2.0);
  // and the mount really is tilted against the floor: the check is not trivially met
  EXPECT_GT(std::acos(up_base.z()) * 180 / M_PI, 0.05);
}
