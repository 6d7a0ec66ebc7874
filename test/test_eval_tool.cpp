// Runs the built pcl_greenseg_eval binary on tiny hand-made PCD files.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

constexpr std::uint32_t U = 0, G = 1, O = 2, A = 3, N = 4;  // greenseg numbering

// The same ten points as test_evaluation's hand-computed case.
const std::vector<std::uint32_t> kTruth = {G, G, G, O, O, O, O, A, A, U};
const std::vector<std::uint32_t> kPred = {G, G, G, G, O, O, O, A, O, A};

struct Result {
  int status = -1;
  std::string out, err;
};

std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string quote(const std::string& arg) {
  std::string quoted = "'";
  for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::size_t lineCount(const std::string& text) {
  std::size_t lines = 0;
  for (char c : text) lines += c == '\n' ? 1 : 0;
  return lines;
}

class EvalTool : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("pcl_greenseg_eval_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Binary PCD with x y z and the labels in a field called `field`.
  fs::path writeCloud(const fs::path& name, const std::vector<std::uint32_t>& labels,
                      const std::string& field = "label") {
    pcl::PointCloud<pcl::PointXYZL> cloud;
    for (std::size_t i = 0; i < labels.size(); ++i) {
      pcl::PointXYZL p;
      p.x = static_cast<float>(i);
      p.y = 0.0F;
      p.z = 1.0F;
      p.label = labels[i];
      cloud.push_back(p);
    }
    pcl::PCLPointCloud2 blob;
    pcl::toPCLPointCloud2(cloud, blob);
    for (auto& f : blob.fields)
      if (f.name == "label") f.name = field;
    const fs::path path = dir_ / name;
    fs::create_directories(path.parent_path());
    EXPECT_EQ(pcl::io::savePCDFile(path.string(), blob, Eigen::Vector4f::Zero(),
                                   Eigen::Quaternionf::Identity(), true),
              0);
    return path;
  }

  Result run(const std::vector<std::string>& args) {
    std::string command = quote(std::string(PCL_GREENSEG_TOOLS_DIR) + "/pcl_greenseg_eval");
    for (const std::string& a : args) command += " " + quote(a);
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    command += " > " + quote(out.string()) + " 2> " + quote(err.string());
    Result r;
    const int raw = std::system(command.c_str());
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = readFile(out);
    r.err = readFile(err);
    return r;
  }

  fs::path dir_;
};

}  // namespace

TEST_F(EvalTool, JsonMatchesHandComputedScores) {
  const Result r = run(
      {writeCloud("pred.pcd", kPred).string(), writeCloud("truth.pcd", kTruth).string(), "-json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["classes"]["ground"]["precision"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(j["classes"]["ground"]["recall"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["classes"]["obstacle"]["iou"].get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(j["classes"]["above"]["recall"].get<double>(), 0.5);
  EXPECT_TRUE(j["classes"]["noise"]["precision"].is_null());
  EXPECT_DOUBLE_EQ(j["mean"]["iou"].get<double>(), (0.75 + 0.6 + 0.5) / 3.0);
  EXPECT_DOUBLE_EQ(j["missed_obstacle_rate"].get<double>(), 0.25);
  EXPECT_EQ(j["confusion_matrix"]["rows"][2][1].get<int>(), 1);
  EXPECT_EQ(j["points"].get<int>(), 9);
  EXPECT_EQ(j["frames"].get<int>(), 1);
}

TEST_F(EvalTool, DefaultPrintsTable) {
  const Result r =
      run({writeCloud("pred.pcd", kPred).string(), writeCloud("truth.pcd", kTruth).string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("precision"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("confusion matrix"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("missed obstacle rate: 0.2500"), std::string::npos) << r.out;
}

TEST_F(EvalTool, DepthBandsSplitTheScoresByTruthDepth) {
  // writeCloud puts every point at depth 1 (z, VIEWPOINT identity): all in [0.5, 2).
  const Result r = run({writeCloud("pred.pcd", kPred).string(),
                        writeCloud("truth.pcd", kTruth).string(), "-depth_bands", "0.5,2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("by depth:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| 0.00 - 0.50 | 0 | 0 | - | - | - | - | - | - |"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| 0.50 - 2.00 | 3 | 4 | 1.000 | 0.750 | 0.750 | 0.600 |"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("ground lost"), std::string::npos) << "no verification fields";
}

TEST_F(EvalTool, SchemesAndFieldNames) {
  // mOSD truth in a field "gt"; prediction in the reference numbering (0 ground, 1 obstacle).
  const Result r = run({writeCloud("pred.pcd", {0, 0, 1, 1, 0}).string(),
                        writeCloud("truth.pcd", {0, 5, 15, 23, 23}, "gt").string(), "-truth_map",
                        "mosd", "-label_scheme", "reference", "-truth_field", "gt", "-json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points"].get<int>(), 3);
  EXPECT_EQ(j["ignored"].get<int>(), 2);
  EXPECT_DOUBLE_EQ(j["classes"]["ground"]["precision"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["missed_obstacle_rate"].get<double>(), 0.5);
}

TEST_F(EvalTool, FoldersMicroAverageAndWriteCsv) {
  writeCloud("pred/a.pcd", {G, G, O});
  writeCloud("truth/a.pcd", {G, O, O});
  writeCloud("pred/b.pcd", {O, G});
  writeCloud("truth/b.pcd", {O, G});
  const fs::path csv = dir_ / "scores.csv";
  const Result r = run({"-pred_dir", (dir_ / "pred").string(), "-truth_dir",
                        (dir_ / "truth").string(), "-csv", csv.string(), "-json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"].get<int>(), 2);
  EXPECT_EQ(j["classes"]["ground"]["tp"].get<int>(), 2);
  EXPECT_EQ(j["classes"]["ground"]["fp"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(j["classes"]["obstacle"]["recall"].get<double>(), 2.0 / 3.0);
  const std::string text = readFile(csv);
  EXPECT_EQ(lineCount(text), 1U + 3U * 5U) << text;
  EXPECT_NE(text.find("\na.pcd,ground,1,1,0,0.5,1,"), std::string::npos) << text;
  EXPECT_LT(text.find("\na.pcd,"), text.find("\nb.pcd,"));
  EXPECT_NE(text.find("\nall,ground,2,1,0,"), std::string::npos) << text;
}

TEST_F(EvalTool, CompareMethodsPrintsThePaperTableAndMedianTimes) {
  writeCloud("truth/a.pcd", {G, G, O, O});
  writeCloud("truth/b.pcd", {G, O});
  writeCloud("base/a.pcd", {G, G, G, O});
  writeCloud("base/b.pcd", {G, G});
  writeCloud("ours/a.pcd", {G, G, O, O});
  writeCloud("ours/b.pcd", {G, O});
  const fs::path times = dir_ / "ours.jsonl";
  {
    std::ofstream out(times);
    out << R"({"points": 4, "timings_ms": {"range_filter": 1.0, "total": 30.0}})" << '\n'
        << R"({"points": 2, "timings_ms": {"total": 10.0}})" << '\n'
        << R"({"points": 2, "timings_ms": {"total": 20.0}})" << '\n';
  }
  const fs::path csv = dir_ / "compare.csv";
  const Result r = run({"-compare",
                        "Base=" + (dir_ / "base").string() + ",Ours=" + (dir_ / "ours").string() +
                            ":" + times.string(),
                        "-truth_dir", (dir_ / "truth").string(), "-csv", csv.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  // Base over both frames: ground tp 3 fp 2 -> P 0.6, IoU 0.6; obstacle R 1/3.
  EXPECT_NE(r.out.find("| Base | 0.600 | 1.000 | 0.600 | 1.000 | 0.333 | 0.333 |"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| 0.0 % | 20.0 |"), std::string::npos) << r.out;  // median of 10, 20, 30
  EXPECT_NE(r.out.find("| **Improvement** |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| class k | P Base | P Ours |"), std::string::npos) << r.out;
  EXPECT_EQ(lineCount(readFile(csv)), 1U + 2U * 3U * 5U);
}

TEST_F(EvalTool, CompareRejectsBadSpecs) {
  writeCloud("truth/a.pcd", {G});
  writeCloud("p/a.pcd", {G});
  const std::string truth = (dir_ / "truth").string(), p = (dir_ / "p").string();
  const std::vector<std::vector<std::string>> bad = {
      {"-compare", "only=" + p, "-truth_dir", truth},                         // one method
      {"-compare", "a=" + p + ",=" + p, "-truth_dir", truth},                 // no name
      {"-compare", "a=" + p + ",b=" + p},                                     // no truth
      {"-compare", "a=" + p + ",b=" + p, "-truth_dir", truth, "-ours", "c"},  // unknown name
      {"-compare", "a=" + p + ",b=" + p + ":" + (dir_ / "none.jsonl").string(), "-truth_dir",
       truth},  // missing times
      {"-compare", "a=" + p + ",b=" + (dir_ / "nope").string(), "-truth_dir", truth},
      {"-pred_dir", p, "-truth_dir", truth, "-base", "a"},  // -base without -compare
  };
  for (const auto& args : bad) {
    const Result r = run(args);
    EXPECT_NE(r.status, 0) << args[1];
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST_F(EvalTool, AgreementInTableJsonAndCsv) {
  // 7 of the 9 points with truth are on the diagonal (the tenth has no truth).
  const std::string pred = writeCloud("pred.pcd", kPred).string();
  const std::string truth = writeCloud("truth.pcd", kTruth).string();
  const Result table = run({pred, truth});
  ASSERT_EQ(table.status, 0) << table.err;
  EXPECT_NE(table.out.find("agreement: 0.777778 (7 of 9 evaluated points in the same class)"),
            std::string::npos)
      << table.out;
  const Result json = run({pred, truth, "-json"});
  ASSERT_EQ(json.status, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  EXPECT_DOUBLE_EQ(j["agreement"].get<double>(), 7.0 / 9.0);
  EXPECT_EQ(j["agreeing_points"].get<int>(), 7);

  // Per frame and micro-averaged, in the last CSV column of every row of the block.
  writeCloud("pred/a.pcd", {G, G, O});
  writeCloud("truth/a.pcd", {G, O, O});
  writeCloud("pred/b.pcd", {O, G});
  writeCloud("truth/b.pcd", {O, G});
  const fs::path csv = dir_ / "scores.csv";
  const Result folders = run({"-pred_dir", (dir_ / "pred").string(), "-truth_dir",
                              (dir_ / "truth").string(), "-csv", csv.string(), "-json"});
  ASSERT_EQ(folders.status, 0) << folders.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(folders.out)["agreement"].get<double>(), 0.8);
  const std::string text = readFile(csv);
  EXPECT_EQ(text.rfind("frame,class,tp,fp,fn,precision,recall,f1,iou,agreement\n", 0), 0U) << text;
  EXPECT_NE(text.find("\na.pcd,mean,"), std::string::npos) << text;
  EXPECT_NE(text.find("\na.pcd,ground,1,1,0,0.5,1,0.6666666667,0.5,0.6666666667\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\nb.pcd,ground,1,0,0,1,1,1,1,1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nall,ground,2,1,0,0.6666666667,1,0.8,0.6666666667,0.8\n"),
            std::string::npos)
      << text;
}

TEST_F(EvalTool, TwoLabellingsOfOneFrame) {
  // What scripts/exactness.sh does: one path's output as prediction, the other's as truth
  // (truth map greenseg). Label 0 of the "truth" (never processed) is left out; a point
  // the prediction leaves 0 where the truth has a class is a disagreement.
  const std::string a = writeCloud("organized.pcd", {G, G, G, O, U, U, N, A}).string();
  const std::string b = writeCloud("kdtree.pcd", {G, G, G, O, U, G, N, A}).string();
  const Result same = run({b, b, "-json"});
  ASSERT_EQ(same.status, 0) << same.err;
  const nlohmann::json s = nlohmann::json::parse(same.out);
  EXPECT_DOUBLE_EQ(s["agreement"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(s["classes"]["ground"]["iou"].get<double>(), 1.0);
  EXPECT_EQ(s["points"].get<int>(), 7);
  const Result r = run({a, b, "-json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["agreement"].get<double>(), 6.0 / 7.0);
  EXPECT_DOUBLE_EQ(j["classes"]["ground"]["iou"].get<double>(), 3.0 / 4.0);
}

TEST_F(EvalTool, VersusScoresASecondLabellingWhereTheTwoDiffer) {
  // test_disagreement's ten points: 5 of 8 differ, 2 / 2 / 1, one lone miss each.
  const std::string truth = writeCloud("truth.pcd", {G, G, O, O, O, A, N, U, G, O}).string();
  const std::string first = writeCloud("first.pcd", {G, O, O, G, G, A, O, G, U, O}).string();
  const std::string second = writeCloud("second.pcd", {G, G, G, O, G, O, A, O, G, O}).string();
  const Result r = run({first, truth, "-versus", second});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("the prediction vs -versus: 5 of 8 points"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("with the prediction at 2 (40.0 %), with -versus at 2 (40.0 %)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("by the prediction alone: 1, by -versus alone: 1"), std::string::npos)
      << r.out;
  const nlohmann::json j =
      nlohmann::json::parse(run({first, truth, "-versus", second, "-json"}).out);
  EXPECT_EQ(j["versus"]["compared"].get<int>(), 8);
  EXPECT_EQ(j["versus"]["differing"].get<int>(), 5);
  EXPECT_DOUBLE_EQ(j["versus"]["agreement"].get<double>(), 3.0 / 8.0);
  EXPECT_EQ(j["versus"]["prediction_right"].get<int>(), 2);
  EXPECT_EQ(j["versus"]["versus_right"].get<int>(), 2);
  EXPECT_EQ(j["versus"]["neither_right"].get<int>(), 1);
  EXPECT_EQ(j["versus"]["obstacles_missed_by_prediction_only"].get<int>(), 1);
  EXPECT_EQ(j["versus"]["obstacles_missed_by_versus_only"].get<int>(), 1);
  EXPECT_EQ(j["points"].get<int>(), 9);  // the prediction's own scores stay as they were
  // Folders: the frames add up, by file name.
  writeCloud("pred/a.pcd", {G, O});
  writeCloud("other/a.pcd", {O, O});
  writeCloud("gt/a.pcd", {G, O});
  writeCloud("pred/b.pcd", {G});
  writeCloud("other/b.pcd", {O});
  writeCloud("gt/b.pcd", {O});
  const Result folders = run({"-pred_dir", (dir_ / "pred").string(), "-truth_dir",
                              (dir_ / "gt").string(), "-versus", (dir_ / "other").string()});
  ASSERT_EQ(folders.status, 0) << folders.err;
  EXPECT_NE(folders.out.find("-versus: 2 of 3 points"), std::string::npos) << folders.out;
  EXPECT_NE(folders.out.find("with the prediction at 1 (50.0 %), with -versus at 1 (50.0 %)"),
            std::string::npos)
      << folders.out;
  EXPECT_NE(folders.out.find("by the prediction alone: 1, by -versus alone: 0"), std::string::npos)
      << folders.out;
}

TEST_F(EvalTool, VersusFailsOnOneLine) {
  const std::string truth = writeCloud("truth.pcd", {G, O}).string();
  const std::string pred = writeCloud("pred.pcd", {G, O}).string();
  const std::string shorter = writeCloud("short.pcd", {G}).string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{pred, truth, "-versus", shorter},
        {pred, truth, "-versus", (dir_ / "nope.pcd").string()},
        {pred, truth, "-versus", pred, "-compare", "a=" + dir_.string()},
        {"-pred_dir", dir_.string(), "-truth_dir", dir_.string(), "-versus", pred}}) {
    const Result r = run(args);
    EXPECT_NE(r.status, 0) << ::testing::PrintToString(args);
    EXPECT_EQ(lineCount(r.err), 1U) << r.err;
  }
  // A frame whose -versus file is missing is that frame's error; the others still count.
  writeCloud("pred/a.pcd", {G});
  writeCloud("gt/a.pcd", {G});
  writeCloud("other/a.pcd", {O});
  writeCloud("pred/b.pcd", {G});
  writeCloud("gt/b.pcd", {G});
  const Result r = run({"-pred_dir", (dir_ / "pred").string(), "-truth_dir", (dir_ / "gt").string(),
                        "-versus", (dir_ / "other").string()});
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(lineCount(r.err), 1U) << r.err;
  EXPECT_NE(r.err.find("b.pcd"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("-versus: 1 of 1 points"), std::string::npos) << r.out;

  // Two frames that fail differently each say their own reason: b has no -versus file,
  // c's has two points against one.
  writeCloud("pred/c.pcd", {G});
  writeCloud("gt/c.pcd", {G});
  writeCloud("other/c.pcd", {O, O});
  const Result two = run({"-pred_dir", (dir_ / "pred").string(), "-truth_dir",
                          (dir_ / "gt").string(), "-versus", (dir_ / "other").string()});
  EXPECT_NE(two.status, 0);
  ASSERT_EQ(lineCount(two.err), 2U) << two.err;
  const std::string first_line = two.err.substr(0, two.err.find('\n'));
  const std::string second_line = two.err.substr(two.err.find('\n') + 1);
  EXPECT_NE(first_line.find("b.pcd"), std::string::npos) << first_line;
  EXPECT_EQ(first_line.find("the two labellings"), std::string::npos) << first_line;
  EXPECT_NE(second_line.find("c.pcd"), std::string::npos) << second_line;
  EXPECT_NE(second_line.find("the two labellings"), std::string::npos) << second_line;
}

TEST_F(EvalTool, FrameWithoutTruthIsAnErrorLine) {
  writeCloud("pred/a.pcd", {G});
  writeCloud("truth/a.pcd", {G});
  writeCloud("pred/lonely.pcd", {G});
  const Result r = run(
      {"-pred_dir", (dir_ / "pred").string(), "-truth_dir", (dir_ / "truth").string(), "-json"});
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(lineCount(r.err), 1U) << r.err;
  EXPECT_NE(r.err.find("lonely.pcd"), std::string::npos) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["frames"].get<int>(), 1);  // the others still count
}

TEST_F(EvalTool, MismatchedSizesFail) {
  const Result r = run({writeCloud("pred.pcd", {G, G}).string(),
                        writeCloud("truth.pcd", {G, G, G}).string(), "-json"});
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(lineCount(r.err), 1U) << r.err;
  EXPECT_NE(r.err.find("3 points"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(EvalTool, MissingFileFails) {
  const Result r =
      run({(dir_ / "nope.pcd").string(), writeCloud("truth.pcd", {G}).string(), "-json"});
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(lineCount(r.err), 1U) << r.err;
  EXPECT_NE(r.err.find("nope.pcd"), std::string::npos) << r.err;
}

TEST_F(EvalTool, MissingFieldFails) {
  const Result r = run({writeCloud("pred.pcd", {G}).string(), writeCloud("truth.pcd", {G}).string(),
                        "-truth_field", "gt"});
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("'gt'"), std::string::npos) << r.err;
}

TEST_F(EvalTool, BadArgumentsFail) {
  const std::string pred = writeCloud("pred.pcd", {G}).string();
  const std::string truth = writeCloud("truth.pcd", {G}).string();
  for (const std::vector<std::string>& args : {std::vector<std::string>{},
                                               {pred},
                                               {pred, truth, "-jsn"},
                                               {pred, truth, "-csv"},
                                               {pred, truth, "-truth_map", "bogus"},
                                               {pred, truth, "-label_scheme", "mosd"},
                                               {"-pred_dir", dir_.string()},
                                               {pred, truth, "-depth_bands", "1,a"},
                                               {pred, truth, "-depth_bands", "2,1"},
                                               {pred, truth, "-depth_bands", "1", "-json"},
                                               {pred, truth, "-config", truth}}) {
    const Result r = run(args);
    EXPECT_NE(r.status, 0) << ::testing::PrintToString(args);
    EXPECT_EQ(lineCount(r.err), 1U) << r.err;
  }
}

TEST_F(EvalTool, HelpListsOptionsWithDefaults) {
  const Result r = run({"-h"});
  EXPECT_EQ(r.status, 0);
  for (const char* option : {"-truth_map", "-label_scheme", "-truth_field", "-pred_field",
                             "-pred_dir", "-truth_dir", "-csv", "-json"}) {
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
  }
  EXPECT_NE(r.out.find("(default: greenseg)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(default: label)"), std::string::npos) << r.out;
}
