// The stage tools (pcl_greenseg_ground_plane ... pcl_greenseg_fuse): chained on files they
// reproduce pcl_greenseg exactly; -negative and -keep_organized behave as pcl::FilterIndices
// with setIndices; bad input is one error line and no output.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <nlohmann/json.hpp>

#include "synthetic_scenes.h"
#include "tool_test_support.h"

namespace pcl_greenseg::test {
namespace {

/// The subsampled cloud's points lie 4x further apart than the full frame's.
const std::vector<std::string> kSubsampledSurface = {"-r_neighbors", "0.05", "-n_neighbors", "10"};
const std::vector<std::string> kSubsampledGrowing = {"-r_growing", "0.05"};

using GreenSegCloud = pcl::PointCloud<PointGreenSeg>;

bool finite(const PointGreenSeg& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

std::size_t countFiniteGround(const GreenSegCloud& cloud) {
  std::size_t count = 0;
  for (const auto& p : cloud) count += finite(p) && p.label == 1 ? 1 : 0;
  return count;
}

std::size_t countNonFinite(const GreenSegCloud& cloud) {
  std::size_t count = 0;
  for (const auto& p : cloud) count += finite(p) ? 0 : 1;
  return count;
}

/// The same point with every field bit for bit (NaN == NaN).
bool sameFields(const PointGreenSeg& a, const PointGreenSeg& b) {
  const auto bits = [](float v) {
    std::uint32_t u = 0;
    std::memcpy(&u, &v, sizeof(u));
    return u;
  };
  return bits(a.x) == bits(b.x) && bits(a.y) == bits(b.y) && bits(a.z) == bits(b.z) &&
         bits(a.rgb) == bits(b.rgb) && a.label == b.label && bits(a.normal_x) == bits(b.normal_x) &&
         bits(a.normal_y) == bits(b.normal_y) && bits(a.normal_z) == bits(b.normal_z) &&
         bits(a.rho) == bits(b.rho) && bits(a.kappa) == bits(b.kappa) &&
         a.neighbours == b.neighbours;
}

std::vector<std::string> concat(std::vector<std::string> first,
                                const std::vector<std::string>& second) {
  first.insert(first.end(), second.begin(), second.end());
  return first;
}

/// The "-plane a,b,c,d" a stage printed.
std::string printedPlane(const std::string& out) {
  const auto at = out.find("-plane ");
  if (at == std::string::npos) return "";
  const auto start = at + 7;
  return out.substr(start, out.find_first_of(" \n", start) - start);
}

class StageTools : public ToolTest {
 protected:
  /// Runs a stage tool that must succeed; returns its stdout.
  std::string stage(const std::string& tool, const std::vector<std::string>& args) {
    const ToolRun r = run(tool, args);
    EXPECT_EQ(r.status, 0) << tool << ' ' << ::testing::PrintToString(args) << ": " << r.err;
    return r.out;
  }

  /// ground_plane (with `base` parameters) and local_surface on the fixture; returns the
  /// printed plane, which local_surface is given too when `pass_plane`.
  std::string baseStages(const std::vector<std::string>& base = {}, bool pass_plane = false) {
    const ToolRun ground =
        run("pcl_greenseg_ground_plane",
            concat({kFixture, path("ground.pcd"), "-transform", kLearn0Transform}, base));
    EXPECT_EQ(ground.status, 0) << ground.err;
    ground_plane_err_ = ground.err;
    plane_ = printedPlane(ground.out);
    std::vector<std::string> surface = {path("ground.pcd"), path("surface.pcd")};
    if (pass_plane) surface = concat(surface, {"-plane", plane_});
    stage("pcl_greenseg_local_surface", concat(surface, kSubsampledSurface));
    return plane_;
  }

  std::vector<std::string> pipelineArguments(const std::vector<std::string>& base) const {
    // The stage tools are the kd-tree reference path; so is this pipeline run.
    return concat(concat(concat({kFixture, path("full.pcd"), "-transform", kLearn0Transform,
                                 "-obstacles", path("full_obstacles.pcd"), "-search", "kdtree"},
                                kSubsampledSurface),
                         kSubsampledGrowing),
                  base);
  }

  /// pcl_greenseg -json into full.pcd and the six stage tools into fused.pcd, with the same
  /// parameters; returns pcl_greenseg's summary. The plane printed by the ground_plane stage
  /// goes to region_growing (it cannot recompute it from the surviving candidates), and to
  /// every stage when `plane_everywhere`.
  nlohmann::json runBothPaths(const std::vector<std::string>& base, bool plane_everywhere) {
    const ToolRun full = run("pcl_greenseg", concat(pipelineArguments(base), {"-json"}));
    EXPECT_EQ(full.status, 0) << full.err;
    baseStages(base, plane_everywhere);
    EXPECT_FALSE(plane_.empty());
    const std::vector<std::string> plane = {"-plane", plane_};
    std::vector<std::string> rho = {path("surface.pcd"), path("rho.pcd"), "-keep_organized"};
    if (plane_everywhere) rho = concat(rho, plane);
    stage("pcl_greenseg_normal_consistency", rho);
    stage("pcl_greenseg_curvature", {path("rho.pcd"), path("kappa.pcd"), "-keep_organized"});
    stage("pcl_greenseg_region_growing",
          concat(concat({path("kappa.pcd"), path("region.pcd"), "-keep_organized"}, plane),
                 kSubsampledGrowing));
    stage("pcl_greenseg_fuse", {path("surface.pcd"), path("region.pcd"), path("fused.pcd"),
                                "-obstacles", path("fused_obstacles.pcd")});
    return nlohmann::json::parse(full.out);
  }

  std::string plane_;             ///< what the last ground_plane stage printed
  std::string ground_plane_err_;  ///< its stderr

  /// A verification filter's four output modes on `input`; `passes` is its test.
  template <typename Passes>
  void checkFilterModes(const std::string& tool, const std::string& input, Passes passes) {
    const GreenSegCloud in = readGreenSegCloud(input);
    const std::size_t tested = countFiniteGround(in);
    std::size_t no_surface = 0;
    for (const auto& p : in)
      no_surface += finite(p) && p.label == 1 && !std::isfinite(p.kappa) ? 1 : 0;
    std::map<std::string, GreenSegCloud> outputs;
    for (const std::string mode : {"plain", "negative", "organized", "negative_organized"}) {
      std::vector<std::string> args = {input, path(mode + ".pcd")};
      if (mode.find("negative") != std::string::npos) args.push_back("-negative");
      if (mode.find("organized") != std::string::npos) args.push_back("-keep_organized");
      stage(tool, args);
      outputs[mode] = readGreenSegCloud(path(mode + ".pcd"));
    }
    const GreenSegCloud& kept = outputs["plain"];
    const GreenSegCloud& failed = outputs["negative"];
    // Only tested points come out, each with all its fields; NaN surfaces fail both ways.
    EXPECT_GT(kept.size(), 0U);
    EXPECT_GT(failed.size(), 0U);
    EXPECT_EQ(kept.size() + failed.size() + no_surface, tested);
    EXPECT_EQ(kept.height, 1U);
    for (const auto& p : kept) ASSERT_TRUE(p.label == 1 && finite(p) && passes(p));
    for (const auto& p : failed) ASSERT_TRUE(p.label == 1 && finite(p) && !passes(p));

    // Every slot kept; only the removed tested points lose x y z, nothing else changes.
    for (const auto& [mode, survivors] :
         {std::pair<std::string, std::size_t>("organized", kept.size()),
          {"negative_organized", failed.size()}}) {
      const GreenSegCloud& out = outputs[mode];
      ASSERT_EQ(out.size(), in.size()) << mode;
      EXPECT_EQ(out.width, in.width) << mode;
      EXPECT_EQ(out.height, in.height) << mode;
      EXPECT_EQ(countFiniteGround(out), survivors) << mode;
      EXPECT_EQ(countNonFinite(out), countNonFinite(in) + tested - survivors) << mode;
      for (std::size_t i = 0; i < in.size(); ++i) {
        PointGreenSeg expected = in[i];
        if (!finite(out[i])) expected.x = expected.y = expected.z = out[i].x;
        ASSERT_TRUE(sameFields(out[i], expected)) << mode << " point " << i;
        if (!(finite(in[i]) && in[i].label == 1)) {
          ASSERT_EQ(finite(out[i]), finite(in[i])) << mode << " untested point " << i;
        }
      }
    }
  }
};

TEST_F(StageTools, ChainReproducesThePipelineBitForBit) {
  const nlohmann::json summary = runBothPaths({}, false);
  const GreenSegCloud pipeline = readGreenSegCloud(path("full.pcd"));
  const GreenSegCloud chain = readGreenSegCloud(path("fused.pcd"));
  ASSERT_EQ(chain.size(), pipeline.size());
  std::size_t different = 0;
  for (std::size_t i = 0; i < chain.size(); ++i) different += chain[i].label != pipeline[i].label;
  EXPECT_EQ(different, 0U);
  // Not only the labels: the same file, surface fields, VIEWPOINT and obstacle cloud included.
  EXPECT_EQ(fileBytes(path("fused.pcd")), fileBytes(path("full.pcd")));
  EXPECT_EQ(fileBytes(path("fused_obstacles.pcd")), fileBytes(path("full_obstacles.pcd")));

  // Every intermediate has the pipeline's count.
  const auto& counts = summary["stages"];
  EXPECT_EQ(countFiniteGround(readGreenSegCloud(path("ground.pcd"))),
            counts["base_ground"].get<std::size_t>());
  EXPECT_EQ(countFiniteGround(readGreenSegCloud(path("rho.pcd"))),
            counts["rho_candidates"].get<std::size_t>());
  EXPECT_EQ(countFiniteGround(readGreenSegCloud(path("kappa.pcd"))),
            counts["kappa_candidates"].get<std::size_t>());
  EXPECT_EQ(countFiniteGround(readGreenSegCloud(path("region.pcd"))),
            counts["region"].get<std::size_t>());
  EXPECT_GT(counts["region"].get<std::size_t>(), 5000U);
  float printed[4] = {};
  ASSERT_EQ(std::sscanf(plane_.c_str(), "%f,%f,%f,%f", &printed[0], &printed[1], &printed[2],
                        &printed[3]),
            4);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(printed[k], summary["plane"]["coefficients"][k].get<float>()) << k;
  }

  // Another label scheme: the same renumbering on both paths.
  ASSERT_EQ(
      run("pcl_greenseg", concat(pipelineArguments({}), {"-label_scheme", "reference"})).status, 0);
  stage("pcl_greenseg_fuse", {path("surface.pcd"), path("region.pcd"), path("fused_ref.pcd"),
                              "-label_scheme", "reference"});
  EXPECT_EQ(fileBytes(path("fused_ref.pcd")), fileBytes(path("full.pcd")));
}

TEST_F(StageTools, PlaneShortOfTheFixedPointIsWarnedAboutAndCanBePassedOn) {
  // Two Eq. 7 refits do not reach the fixed point on this frame: the ground_plane stage says
  // so, and with its -plane given to every later stage the chain still matches.
  const std::vector<std::string> refits = {"-plane_refinement_iterations", "2"};
  runBothPaths(refits, true);
  EXPECT_NE(ground_plane_err_.find("warning: plane_refinement_iterations ended"), std::string::npos)
      << ground_plane_err_;
  EXPECT_EQ(fileBytes(path("fused.pcd")), fileBytes(path("full.pcd")));
}

TEST_F(StageTools, FixtureIsLearn0SubsampledByFour) {
  const std::string source = std::string(PCL_GREENSEG_TEST_DATA_DIR) + "/mosd/learn0.pcd";
  ASSERT_TRUE(fs::exists(source)) << "missing data file " << source;
  pcl::PCLPointCloud2 full, small;
  ASSERT_EQ(pcl::io::loadPCDFile(source, full), 0);
  ASSERT_EQ(pcl::io::loadPCDFile(kFixture, small), 0);
  ASSERT_EQ(small.width, 160U);
  ASSERT_EQ(small.height, 120U);
  ASSERT_EQ(small.point_step, full.point_step);
  ASSERT_EQ(small.fields.size(), full.fields.size());
  for (std::size_t f = 0; f < small.fields.size(); ++f)
    EXPECT_EQ(small.fields[f].name, full.fields[f].name);
  for (std::uint32_t row = 0; row < small.height; ++row)
    for (std::uint32_t column = 0; column < small.width; ++column)
      ASSERT_EQ(std::memcmp(&small.data[row * small.row_step + column * small.point_step],
                            &full.data[4 * row * full.row_step + 4 * column * full.point_step],
                            full.point_step),
                0)
          << row << ' ' << column;
}

TEST_F(StageTools, NormalConsistencyModesAreFilterIndicesModes) {
  baseStages();
  const GreenSegCloud in = readGreenSegCloud(path("surface.pcd"));
  ASSERT_GT(countFiniteGround(in), 5000U);
  checkFilterModes("pcl_greenseg_normal_consistency", path("surface.pcd"),
                   [](const PointGreenSeg& p) { return p.rho >= 0.9F; });
}

TEST_F(StageTools, CurvatureModesAreFilterIndicesModes) {
  baseStages();
  checkFilterModes("pcl_greenseg_curvature", path("surface.pcd"),
                   [](const PointGreenSeg& p) { return p.kappa <= 0.05F; });
}

TEST_F(StageTools, RegionGrowingWritesTheRegionOrKeepsEverySlot) {
  const std::string plane = baseStages();
  // A strict rho_min leaves holes, so the region is a part of the candidates.
  const std::vector<std::string> strict = {"-plane", plane, "-rho_min", "0.9995"};
  const std::string out =
      stage("pcl_greenseg_region_growing",
            concat(concat({path("surface.pcd"), path("region.pcd")}, strict), kSubsampledGrowing));
  stage(
      "pcl_greenseg_region_growing",
      concat(concat({path("surface.pcd"), path("region_organized.pcd"), "-keep_organized"}, strict),
             kSubsampledGrowing));
  const GreenSegCloud in = readGreenSegCloud(path("surface.pcd"));
  const GreenSegCloud region = readGreenSegCloud(path("region.pcd"));
  const GreenSegCloud organized = readGreenSegCloud(path("region_organized.pcd"));
  const std::size_t candidates = countFiniteGround(in);
  EXPECT_NE(out.find("region " + std::to_string(region.size()) + " of " +
                     std::to_string(candidates) + " candidates, seed "),
            std::string::npos)
      << out;
  EXPECT_GT(region.size(), 100U);
  EXPECT_LT(region.size(), candidates);
  for (const auto& p : region) ASSERT_TRUE(p.label == 1 && finite(p) && p.rho >= 0.9995F);
  ASSERT_EQ(organized.size(), in.size());
  EXPECT_EQ(organized.height, in.height);
  EXPECT_EQ(countFiniteGround(organized), region.size());
  EXPECT_EQ(countNonFinite(organized), countNonFinite(in) + candidates - region.size());
}

TEST_F(StageTools, LocalSurfaceWithoutGroundWritesTheCloudUnchanged) {
  Cloud wall;  // no plane within max_incline, so no label-1 point
  for (int j = 0; j <= 40; ++j)
    for (int k = 0; k <= 40; ++k)
      wall.push_back(
          point(1.5F, -0.4F + 0.02F * static_cast<float>(j), 0.2F + 0.02F * static_cast<float>(k)));
  finishUnorganized(wall);
  ASSERT_EQ(pcl::io::savePCDFileBinary(path("wall.pcd"), wall), 0);
  const std::string ground = stage("pcl_greenseg_ground_plane", {path("wall.pcd"), path("g.pcd")});
  EXPECT_NE(ground.find("no plane"), std::string::npos) << ground;
  const std::string out = stage("pcl_greenseg_local_surface", {path("g.pcd"), path("s.pcd")});
  EXPECT_NE(out.find("no label-1 points"), std::string::npos) << out;
  EXPECT_EQ(fileBytes(path("s.pcd")), fileBytes(path("g.pcd")));
  for (const std::string tool : {"pcl_greenseg_normal_consistency", "pcl_greenseg_curvature",
                                 "pcl_greenseg_region_growing"}) {
    stage(tool, {path("s.pcd"), path("empty.pcd")});
    EXPECT_EQ(readGreenSegCloud(path("empty.pcd")).size(), 0U) << tool;
    stage(tool, {path("s.pcd"), path("same.pcd"), "-keep_organized"});
    EXPECT_EQ(readGreenSegCloud(path("same.pcd")).size(), wall.size()) << tool;
  }
}

TEST_F(StageTools, HelpListsEachToolsOptionsWithDefaults) {
  const std::map<std::string, std::vector<std::string>> options = {
      {"pcl_greenseg_ground_plane",
       {"-transform", "-extrinsics_table", "-json", "-config", "-max_surface_height",
        "-max_incline", "-plane_method", "-ransac_seed", "-plane_refinement_iterations"}},
      {"pcl_greenseg_local_surface", {"-plane", "-config", "-r_neighbors", "-n_neighbors"}},
      {"pcl_greenseg_normal_consistency", {"-plane", "-negative", "-keep_organized", "-rho_min"}},
      {"pcl_greenseg_curvature", {"-negative", "-keep_organized", "-kappa_max"}},
      {"pcl_greenseg_region_growing",
       {"-plane", "-keep_organized", "-max_surface_height", "-rho_min", "-r_growing", "-seed_rule",
        "-seed_band", "-max_step"}},
      {"pcl_greenseg_fuse", {"-obstacles", "-label_scheme", "-kappa_noise"}},
  };
  for (const auto& [tool, names] : options) {
    const ToolRun r = run(tool, {"-h"});
    EXPECT_EQ(r.status, 0) << tool;
    EXPECT_EQ(r.out.rfind("Syntax is: " + tool + " ", 0), 0U) << r.out;
    for (const std::string& name : names)
      EXPECT_NE(r.out.find("  " + name + " "), std::string::npos) << tool << ' ' << name;
    EXPECT_NE(r.out.find("(default: "), std::string::npos) << tool;
  }
  EXPECT_NE(run("pcl_greenseg_region_growing", {"-h"}).out.find("(default: band)"),
            std::string::npos);
  EXPECT_NE(run("pcl_greenseg_fuse", {"-h"}).out.find("(default: 0.25)"), std::string::npos);
}

TEST_F(StageTools, BadInputIsOneErrorLineAndNoOutput) {
  baseStages();
  stage("pcl_greenseg_region_growing",
        concat({path("surface.pcd"), path("region.pcd"), "-keep_organized"}, kSubsampledGrowing));
  stage("pcl_greenseg_region_growing", {path("surface.pcd"), path("region_only.pcd")});
  // A region cloud whose points are not the base cloud's.
  GreenSegCloud moved = readGreenSegCloud(path("region.pcd"));
  for (auto& p : moved)
    if (finite(p) && p.label == 1) {
      p.x += 1.0F;
      break;
    }
  ASSERT_EQ(pcl::io::savePCDFileBinary(path("moved.pcd"), moved), 0);

  const std::string missing = path("missing.pcd"), surface = path("surface.pcd");
  const std::string out = path("out.pcd");
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"pcl_greenseg_ground_plane", {missing, out}},
      {"pcl_greenseg_ground_plane", {kFixture, out, "-transform", "1,0,0,0,0,1,0,0,0,0,2,0"}},
      {"pcl_greenseg_ground_plane", {kFixture, out, "-rho_min", "0.5"}},  // not its stage's
      {"pcl_greenseg_ground_plane", {kFixture, out, "-max_incline", "-3"}},
      {"pcl_greenseg_local_surface", {missing, out}},
      {"pcl_greenseg_local_surface", {kFixture, out}},  // mOSD labels, not greenseg ones
      {"pcl_greenseg_local_surface", {path("ground.pcd"), out, "-r_neighbors", "0"}},
      {"pcl_greenseg_local_surface", {path("ground.pcd"), out, "-plane", "0,0,0,1"}},
      {"pcl_greenseg_local_surface", {path("ground.pcd")}},
      {"pcl_greenseg_normal_consistency", {path("ground.pcd"), path("no/folder/out.pcd")}},
      {"pcl_greenseg_normal_consistency", {surface, out, "-rho_min", "1.5"}},
      {"pcl_greenseg_normal_consistency", {surface, out, "-plane", "1,2,3"}},
      {"pcl_greenseg_normal_consistency", {surface, out, "-plane", "1,2,3,x"}},
      {"pcl_greenseg_normal_consistency", {surface, out, "-keep_organised"}},
      {"pcl_greenseg_normal_consistency", {kFixture, out}},
      {"pcl_greenseg_curvature", {surface, out, "-kappa_max"}},
      {"pcl_greenseg_curvature", {dir_.string(), out}},
      {"pcl_greenseg_curvature", {surface, out, surface}},
      {"pcl_greenseg_region_growing", {surface, out, "-seed_rule", "nearest"}},
      {"pcl_greenseg_region_growing", {surface, out, "-plane", "nan,0,1,0"}},
      {"pcl_greenseg_fuse", {surface, path("region_only.pcd"), out}},  // not -keep_organized
      {"pcl_greenseg_fuse", {surface, path("moved.pcd"), out}},
      {"pcl_greenseg_fuse", {kFixture, path("region.pcd"), out}},
      {"pcl_greenseg_fuse", {surface, path("region.pcd"), out, "-label_scheme", "mosd"}},
      {"pcl_greenseg_fuse", {surface, path("region.pcd")}},
      {"pcl_greenseg_fuse",
       {surface, path("region.pcd"), out, "-obstacles", path("no/folder/obstacles.pcd")}},
  };
  for (const auto& [tool, args] : cases) {
    const ToolRun r = run(tool, args);
    EXPECT_TRUE(failedWithOneErrorLine(r)) << tool << ' ' << ::testing::PrintToString(args);
    EXPECT_NE(r.err.find(tool + ": error: "), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << tool << ' ' << ::testing::PrintToString(args);
    fs::remove(out);
  }
  EXPECT_FALSE(fs::exists(dir_ / "no"));
  // Sanity: the same fuse with good arguments works.
  stage("pcl_greenseg_fuse", {surface, path("region.pcd"), out});
}

}  // namespace
}  // namespace pcl_greenseg::test
