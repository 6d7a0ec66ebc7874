// The pcl_greenseg tool as a user meets it: exit codes, one-line errors, no partial output,
// the hard-but-valid clouds, -json, determinism, organization, label schemes, batch mode.

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <pcl/io/pcd_io.h>
#include <nlohmann/json.hpp>

#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/io/parameters_io.h"
#include "synthetic_scenes.h"
#include "tool_test_support.h"

namespace pcl_greenseg::test {
namespace {

void writeBinary(const std::string& path, const Cloud& cloud) {
  ASSERT_EQ(pcl::io::savePCDFileBinary(path, cloud), 0) << path;
}

/// A floor with a box, in base_link: the ordinary case.
Cloud floorScene() {
  Cloud cloud;
  addFloor(cloud, 0.6F, 2.0F, -0.6F, 0.6F, 0.01F);
  addBox(cloud, 1.2F, 1.4F, -0.1F, 0.1F, 0.3F, 0.01F);
  finishUnorganized(cloud);
  return cloud;
}

class PclGreenSegTool : public ToolTest {
 protected:
  ToolRun greenseg(const std::vector<std::string>& args) const { return run("pcl_greenseg", args); }

  /// Runs with `args` after "input output" and expects a clean failure with no output.
  void expectCleanFailure(const std::string& input, const std::vector<std::string>& args = {},
                          const std::string& output = "") {
    const std::string out = output.empty() ? path("out/result.pcd") : output;
    std::vector<std::string> all = {input, out};
    all.insert(all.end(), args.begin(), args.end());
    const ToolRun r = greenseg(all);
    EXPECT_TRUE(failedWithOneErrorLine(r)) << input << ' ' << ::testing::PrintToString(args);
    EXPECT_FALSE(fs::exists(out)) << out;
    if (fs::exists(dir_ / "out")) {  // not even a temporary file is left behind
      EXPECT_TRUE(fs::is_empty(dir_ / "out")) << ::testing::PrintToString(args);
    }
  }

  void SetUp() override {
    ToolTest::SetUp();
    fs::create_directories(dir_ / "out");
    writeBinary(path("scene.pcd"), floorScene());
  }
};

TEST_F(PclGreenSegTool, HelpListsEveryParameterWithItsDefault) {
  const ToolRun r = greenseg({"-h"});
  EXPECT_EQ(r.status, 0);
  std::vector<YamlEntry> entries;
  std::string error;
  ASSERT_TRUE(parseFlatYaml(toYaml(GreenSegParameters()), entries, error)) << error;
  ASSERT_GT(entries.size(), 20U);
  for (const auto& entry : entries) {
    const auto at = r.out.find("-" + entry.key + " <value>");
    ASSERT_NE(at, std::string::npos) << entry.key;
    const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
    EXPECT_NE(line.find("(default: " + entry.values.front() + ")"), std::string::npos) << line;
  }
  for (const char* option : {"-config", "-transform", "-extrinsics", "-extrinsics_table", "-method",
                             "-obstacles", "-input_dir", "-json", "-label_scheme"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
}

TEST_F(PclGreenSegTool, NoArgumentsPrintsHelpAndFails) {
  const ToolRun r = greenseg({});
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("Syntax is: pcl_greenseg"), std::string::npos) << r.out;
}

TEST_F(PclGreenSegTool, UnreadableInputsFailWithOneLine) {
  expectCleanFailure(path("missing.pcd"));
  expectCleanFailure(dir_.string());  // a directory
  std::ofstream(path("empty.pcd")).close();
  expectCleanFailure(path("empty.pcd"));

  std::mt19937 random(7);
  std::string noise(8192, '\0');
  for (char& c : noise) c = static_cast<char>(random() & 0xFF);
  std::ofstream(path("random.pcd"), std::ios::binary) << noise;
  expectCleanFailure(path("random.pcd"));

  const std::string whole = fileBytes(path("scene.pcd"));
  std::ofstream(path("truncated.pcd"), std::ios::binary) << whole.substr(0, whole.size() / 2);
  expectCleanFailure(path("truncated.pcd"));

  pcl::PointCloud<pcl::Normal> no_xyz;
  no_xyz.resize(10);
  ASSERT_EQ(pcl::io::savePCDFileBinary(path("no_xyz.pcd"), no_xyz), 0);
  expectCleanFailure(path("no_xyz.pcd"));
}

TEST_F(PclGreenSegTool, BadOptionsFailWithOneLine) {
  const std::string scene = path("scene.pcd");
  expectCleanFailure(scene, {"-bogus"});
  expectCleanFailure(scene, {"-rho_min", "1.5"});
  expectCleanFailure(scene, {"-rho_min"});  // value missing
  std::ofstream(path("config.yaml")) << "rho_min: 0.8\nno_such_key: 1\n";
  expectCleanFailure(scene, {"-config", path("config.yaml")});
  expectCleanFailure(scene, {"-transform", "1,0,0,0,0,1,0,0,0,0,2,0"});  // scales z
  expectCleanFailure(scene, {"-method", "fancy"});
  expectCleanFailure(scene, {"-label_scheme", "mosd"});
}

TEST_F(PclGreenSegTool, OutputIntoMissingFolderFailsWithOneLine) {
  expectCleanFailure(path("scene.pcd"), {}, path("no/such/folder/out.pcd"));
  EXPECT_FALSE(fs::exists(dir_ / "no"));
}

TEST_F(PclGreenSegTool, FailedObstacleWriteLeavesNoLabelledCloud) {
  expectCleanFailure(path("scene.pcd"), {"-obstacles", path("no/such/folder/obstacles.pcd")});
}

TEST_F(PclGreenSegTool, HardButValidCloudsAreLabelledWithoutAPlane) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  Cloud all_nan;
  for (int i = 0; i < 100; ++i) all_nan.push_back(point(kNaN, kNaN, kNaN));
  all_nan.width = 10;
  all_nan.height = 10;
  all_nan.is_dense = false;
  Cloud single;
  single.push_back(point(1.0F, 0.0F, 0.0F));
  Cloud wall;  // only a wall in view: no plane within max_incline
  for (int j = 0; j <= 50; ++j)
    for (int k = 0; k <= 50; ++k)
      wall.push_back(
          point(1.5F, -0.5F + 0.02F * static_cast<float>(j), 0.2F + 0.02F * static_cast<float>(k)));
  finishUnorganized(single);
  finishUnorganized(wall);

  const std::vector<std::pair<std::string, const Cloud*>> cases = {
      {"nan", &all_nan}, {"single", &single}, {"wall", &wall}};
  for (const auto& [name, cloud] : cases) {
    writeBinary(path(name + ".pcd"), *cloud);
    const std::string out = path("out/" + name + ".pcd");
    const ToolRun r = greenseg({path(name + ".pcd"), out});
    ASSERT_EQ(r.status, 0) << name << ": " << r.err;
    EXPECT_NE(r.out.find("no plane"), std::string::npos) << name << ": " << r.out;
    const auto labelled = readGreenSegCloud(out);
    ASSERT_EQ(labelled.size(), cloud->size()) << name;
    EXPECT_EQ(labelled.width, cloud->width) << name;
    for (const auto& p : labelled) {
      ASSERT_LE(p.label, 4U) << name;
      ASSERT_NE(p.label, 1U) << name << ": ground without a plane";
    }
  }
}

TEST_F(PclGreenSegTool, JsonIsOneParseableObject) {
  const ToolRun r = greenseg({path("scene.pcd"), path("out/scene.pcd"), "-json"});
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(linesOf(r.out).size(), 1U) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.is_object());
  EXPECT_GT(j["labels"]["ground"].get<int>(), 3000);
  EXPECT_GT(j["labels"]["obstacle"].get<int>(), 100);
  EXPECT_TRUE(j["plane"]["found"].get<bool>());
  EXPECT_EQ(j["plane"]["coefficients"].size(), 4U);
  EXPECT_GT(j["timings_ms"]["total"].get<double>(), 0.0);
}

TEST_F(PclGreenSegTool, RealtimeTakesTheDecimatedBoxPathUnderTheFlags) {
  const ToolRun fast = greenseg(
      {kFixture, path("out/fast.pcd"), "-transform", kLearn0Transform, "-realtime", "-json"});
  ASSERT_EQ(fast.status, 0) << fast.err;
  const nlohmann::json j = nlohmann::json::parse(fast.out);
  EXPECT_EQ(j["search"], "box");
  EXPECT_TRUE(j["timings_ms"].contains("upsampling"));  // decimation 2
  EXPECT_GT(j["labels"]["ground"].get<int>(), 3000);
  // A flag after it wins: every pixel, still the box path.
  const ToolRun full = greenseg({kFixture, path("out/full.pcd"), "-transform", kLearn0Transform,
                                 "-realtime", "-decimation", "1", "-json"});
  ASSERT_EQ(full.status, 0) << full.err;
  const nlohmann::json k = nlohmann::json::parse(full.out);
  EXPECT_EQ(k["search"], "box");
  EXPECT_FALSE(k["timings_ms"].contains("upsampling"));
}

TEST_F(PclGreenSegTool, TwoRunsWriteIdenticalFiles) {
  for (const char* name : {"a.pcd", "b.pcd"}) {
    const ToolRun r = greenseg({kFixture, path(std::string("out/") + name), "-transform",
                                kLearn0Transform, "-obstacles", path(std::string("obs_") + name)});
    ASSERT_EQ(r.status, 0) << r.err;
  }
  EXPECT_EQ(fileBytes(path("out/a.pcd")), fileBytes(path("out/b.pcd")));
  EXPECT_EQ(fileBytes(path("obs_a.pcd")), fileBytes(path("obs_b.pcd")));
}

TEST_F(PclGreenSegTool, BinaryOutputHoldsTheSameCloudUncompressed) {
  const std::string compressed = path("out/compressed.pcd"), binary = path("out/binary.pcd");
  ASSERT_EQ(greenseg({kFixture, compressed, "-transform", kLearn0Transform}).status, 0);
  const ToolRun r = greenseg({kFixture, binary, "-transform", kLearn0Transform, "-obstacles",
                              path("obstacles.pcd"), "-output_format", "binary"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const std::string& file : {binary, path("obstacles.pcd")})
    EXPECT_NE(fileBytes(file).find("\nDATA binary\n"), std::string::npos) << file;
  EXPECT_NE(fileBytes(compressed).find("\nDATA binary_compressed\n"), std::string::npos);
  const auto a = readGreenSegCloud(compressed), b = readGreenSegCloud(binary);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(b.width, 160U);
  EXPECT_EQ(b.height, 120U);
  // Every field bit for bit (NaN included); the struct's padding is no field.
  const auto fields = [](const PointGreenSeg& p) {
    return std::array<float, 9>{p.x,        p.y,        p.z,   p.rgb,  p.normal_x,
                                p.normal_y, p.normal_z, p.rho, p.kappa};
  };
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].label, b[i].label) << i;
    ASSERT_EQ(a[i].neighbours, b[i].neighbours) << i;
    const auto fa = fields(a[i]), fb = fields(b[i]);
    ASSERT_EQ(std::memcmp(fa.data(), fb.data(), sizeof(fa)), 0) << i;
  }
  const ToolRun bad = greenseg({kFixture, path("bad.pcd"), "-output_format", "ascii"});
  EXPECT_TRUE(failedWithOneErrorLine(bad));
  EXPECT_NE(bad.err.find("-output_format 'ascii' is not one of"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(path("bad.pcd")));
}

TEST_F(PclGreenSegTool, OrganizedInputStaysOrganizedAndSchemesRenumber) {
  const std::string greenseg_out = path("out/greenseg.pcd"), reference_out = path("reference.pcd");
  ASSERT_EQ(greenseg({kFixture, greenseg_out, "-transform", kLearn0Transform}).status, 0);
  const ToolRun r = greenseg(
      {kFixture, reference_out, "-transform", kLearn0Transform, "-label_scheme", "reference"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto ours = readGreenSegCloud(greenseg_out);
  const auto theirs = readGreenSegCloud(reference_out);
  EXPECT_EQ(ours.width, 160U);
  EXPECT_EQ(ours.height, 120U);
  ASSERT_EQ(theirs.size(), ours.size());
  EXPECT_EQ(theirs.height, 120U);
  // greenseg 0 unknown 1 ground 2 obstacle 3 above 4 noise -> reference 255 0 1 2 3.
  const std::uint32_t to_reference[] = {255, 0, 1, 2, 3};
  std::size_t ground = 0;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    ASSERT_LE(ours[i].label, 4U);
    ASSERT_EQ(theirs[i].label, to_reference[ours[i].label]) << i;
    ground += ours[i].label == 1 ? 1 : 0;
  }
  EXPECT_GT(ground, 5000U);
}

TEST_F(PclGreenSegTool, BatchGoesOnPastABadFrame) {
  fs::create_directories(dir_ / "in");
  fs::copy_file(path("scene.pcd"), dir_ / "in" / "a.pcd");
  fs::copy_file(path("scene.pcd"), dir_ / "in" / "b.pcd");
  std::ofstream(dir_ / "in" / "c.pcd") << "VERSION 0.7\nFIELDS x y z\nthis is not a PCD file\n";
  const ToolRun r = greenseg({"-input_dir", path("in"), "-output_dir", path("batch")});
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(fs::exists(dir_ / "batch" / "a.pcd"));
  EXPECT_TRUE(fs::exists(dir_ / "batch" / "b.pcd"));
  EXPECT_FALSE(fs::exists(dir_ / "batch" / "c.pcd"));
  std::size_t about_c = 0;
  for (const std::string& line : linesOf(r.err)) {
    if (line.find("error") == std::string::npos) continue;
    EXPECT_EQ(line.find("a.pcd"), std::string::npos) << line;
    EXPECT_EQ(line.find("b.pcd"), std::string::npos) << line;
    about_c += line.find("c.pcd") != std::string::npos ? 1 : 0;
  }
  EXPECT_EQ(about_c, 1U) << r.err;
  EXPECT_EQ(linesOf(r.out).size(), 2U) << r.out;  // one summary per good frame
}

TEST_F(PclGreenSegTool, EveryMethodLabelsTheRealFixture) {
  // The organized 160x120 learn0 fixture on its calibrated mount, through all five methods:
  // each writes an organized labelled cloud and names itself in the JSON summary.
  for (const std::string method :
       {"greenseg", "base", "column_scan", "sac_plane", "organized_multiplane"}) {
    const std::string out = path("out/" + method + ".pcd");
    const ToolRun r =
        greenseg({kFixture, out, "-transform", kLearn0Transform, "-method", method, "-json"});
    ASSERT_EQ(r.status, 0) << method << ": " << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["method"], method);
    EXPECT_GT(j["labels"]["ground"].get<int>(), 5000) << method;
    EXPECT_GT(j["labels"]["obstacle"].get<int>(), 100) << method;
    const auto labelled = readGreenSegCloud(out);
    EXPECT_EQ(labelled.width, 160U) << method;
    EXPECT_EQ(labelled.height, 120U) << method;
  }
  const ToolRun shipped =
      greenseg({kFixture, path("out/shipped.pcd"), "-transform", kLearn0Transform, "-method",
                "column_scan", "-column_scan_defaults", "shipped", "-json"});
  ASSERT_EQ(shipped.status, 0) << shipped.err;
}

TEST_F(PclGreenSegTool, MethodErrorsAreOneLine) {
  const ToolRun unknown = greenseg({kFixture, path("out/x.pcd"), "-method", "kmeans"});
  EXPECT_TRUE(failedWithOneErrorLine(unknown));
  EXPECT_NE(unknown.err.find("column_scan, sac_plane, organized_multiplane"), std::string::npos)
      << unknown.err;
  EXPECT_TRUE(failedWithOneErrorLine(
      greenseg({kFixture, path("out/x.pcd"), "-column_scan_defaults", "intel"})));
  // The column scan walks image columns: an unorganized cloud has none.
  const ToolRun flat =
      greenseg({path("scene.pcd"), path("out/flat.pcd"), "-method", "column_scan"});
  EXPECT_TRUE(failedWithOneErrorLine(flat));
  EXPECT_NE(flat.err.find("organized"), std::string::npos) << flat.err;
  EXPECT_FALSE(fs::exists(path("out/flat.pcd")));
}

TEST_F(PclGreenSegTool, TheSlowerPathIsSaidOnceWithWhy) {
  // An unorganized cloud takes the voxel path: one note on stderr, why and the cost.
  const ToolRun flat = greenseg({path("scene.pcd"), path("out/flat.pcd")});
  ASSERT_EQ(flat.status, 0) << flat.err;
  const auto lines = linesOf(flat.err);
  std::size_t notes = 0;
  for (const std::string& line : lines) {
    if (line.find("note:") == std::string::npos) continue;
    ++notes;
    EXPECT_NE(line.find("the voxel path"), std::string::npos) << line;
    EXPECT_NE(line.find("the cloud is not organized"), std::string::npos) << line;
  }
  EXPECT_EQ(notes, 1U) << flat.err;
  // The organized fixture takes the organized path: nothing to say.
  const ToolRun organized = greenseg({kFixture, path("out/organized.pcd")});
  ASSERT_EQ(organized.status, 0) << organized.err;
  EXPECT_EQ(organized.err.find("note:"), std::string::npos) << organized.err;
}

}  // namespace
}  // namespace pcl_greenseg::test
