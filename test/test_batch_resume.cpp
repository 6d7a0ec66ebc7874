// Batches lose nothing (issue 7): pcl_greenseg -input_dir / -bag report a bad frame and go
// on, stop cleanly after the frame in hand on SIGINT / SIGTERM, and -resume skips the frames
// already done, removing what an interrupted run left.

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "bag_test_writer.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "pcl_greenseg/io/ros_messages.h"
#include "tool_test_support.h"

namespace pcl_greenseg::test {
namespace {

const std::string kBag =
    std::string(PCL_GREENSEG_TEST_DATA_DIR) + "/realsense_d435/single_depth_color_640x480.bag";

bool isComplete(const fs::path& file) {
  PCDCloud cloud;
  std::string error;
  return loadPCD(file.string(), cloud, error);
}

/// File names in `folder`, sorted (none when it does not exist).
std::vector<std::string> namesIn(const fs::path& folder) {
  std::set<std::string> names;
  if (!fs::exists(folder)) return {};
  for (const auto& entry : fs::directory_iterator(folder)) names.insert(entry.path().filename());
  return {names.begin(), names.end()};
}

std::size_t countLinesWith(const std::string& text, const std::string& part) {
  std::size_t count = 0;
  for (const std::string& line : linesOf(text)) count += line.find(part) != std::string::npos;
  return count;
}

/// A RealSense-layout bag (sensor_0/Depth_0 with camera_info and Depth Units) of `frames`
/// 16x12 depth images of a wall 1 m away; the frames in `bad` have encoding rgb8, a message
/// RealSenseBag rejects while the recording around it stays readable.
bag_test::Bytes depthBag(int frames, const std::set<int>& bad) {
  bag_test::BagWriter writer;
  const std::string prefix = "/device_0/sensor_0/";
  writer.addConnection(
      {1, prefix + "Depth_0/image/data", "sensor_msgs/Image", ros_md5::kImage, ""});
  writer.addConnection(
      {2, prefix + "Depth_0/info/camera_info", "sensor_msgs/CameraInfo", ros_md5::kCameraInfo, ""});
  writer.addConnection(
      {3, prefix + "option/Depth Units/value", "std_msgs/Float32", ros_md5::kFloat32, ""});
  RosCameraInfo info;
  info.width = 16;
  info.height = 12;
  info.distortion_model = "Brown Conrady";
  info.D = {0, 0, 0, 0, 0};
  info.K = {20, 0, 7.5, 0, 20, 5.5, 0, 0, 1};
  writer.addMessage(2, {0, 1}, bag_test::serialize(info));
  writer.addMessage(3, {0, 1}, bag_test::serializeFloat32(0.001F));
  for (int f = 0; f < frames; ++f) {
    RosImage image;
    image.header = {std::uint32_t(f), {100, std::uint32_t(1000 * f)}, "0"};
    image.width = 16;
    image.height = 12;
    image.encoding = bad.count(f) > 0 ? "rgb8" : "mono16";
    image.step = 32;
    for (int i = 0; i < 16 * 12; ++i) {
      image.data.push_back(0xe8);  // 1000 mm, little-endian
      image.data.push_back(0x03);
    }
    writer.addMessage(1, {1, std::uint32_t(f)}, bag_test::serialize(image));
  }
  return writer.build("none");
}

class BatchResume : public ToolTest {
 protected:
  /// `count` copies of the 160x120 learn0 fixture, in[01..count].pcd.
  void copiesOfTheFixture(int count) const {
    fs::create_directories(dir_ / "in");
    for (int k = 1; k <= count; ++k) {
      const std::string name = (k < 10 ? "f0" : "f") + std::to_string(k) + ".pcd";
      fs::copy_file(kFixture, dir_ / "in" / name);
    }
  }

  std::vector<std::string> folderBatch(const std::vector<std::string>& extra = {}) const {
    std::vector<std::string> args = {"-input_dir", path("in"),   "-output_dir",
                                     path("out"),  "-transform", kLearn0Transform};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }

  /// Starts pcl_greenseg with `args` (stdout and stderr into captured/), sends `signal` as
  /// soon as `first_output` exists, and returns its exit status (1000 + signal if killed).
  ToolRun interruptWhenWritten(const std::vector<std::string>& args, const fs::path& first_output,
                               int signal) const {
    const std::string tool = std::string(PCL_GREENSEG_TOOLS_DIR) + "/pcl_greenseg";
    const fs::path out = dir_ / "captured" / "stdout", err = dir_ / "captured" / "stderr";
    std::vector<std::string> argv_strings = {tool};
    argv_strings.insert(argv_strings.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& arg : argv_strings) argv.push_back(arg.data());
    argv.push_back(nullptr);
    const pid_t child = ::fork();
    if (child == 0) {
      const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(out_fd, 1);
      ::dup2(err_fd, 2);
      ::execv(tool.c_str(), argv.data());
      ::_exit(127);
    }
    ToolRun result;
    if (child < 0) return result;
    // Not a timed assertion: a safety stop so that a tool that never writes cannot hang ctest.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    int raw = 0;
    bool exited = false;
    while (!fs::exists(first_output) && std::chrono::steady_clock::now() < deadline) {
      if (::waitpid(child, &raw, WNOHANG) == child) {
        exited = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (!exited) {
      ::kill(child, signal);
      ::waitpid(child, &raw, 0);
    }
    // 128 + signal only from the tool's own exit: a tool the signal killed reads 1000 + it.
    result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 1000 + WTERMSIG(raw);
    result.out = fileBytes(out);
    result.err = fileBytes(err);
    return result;
  }
};

TEST_F(BatchResume, ABadFrameAmongGoodOnesIsReportedAndSkipped) {
  copiesOfTheFixture(3);
  const std::string bytes = fileBytes(kFixture);
  std::ofstream(dir_ / "in" / "f02b.pcd", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const ToolRun r = run("pcl_greenseg", folderBatch());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(namesIn(dir_ / "out"), (std::vector<std::string>{"f01.pcd", "f02.pcd", "f03.pcd"}));
  for (const char* name : {"f01.pcd", "f02.pcd", "f03.pcd"})
    EXPECT_TRUE(isComplete(dir_ / "out" / name)) << name;
  EXPECT_EQ(countLinesWith(r.err, "pcl_greenseg: error: "), 2U) << r.err;  // the frame, the total
  EXPECT_EQ(countLinesWith(r.err, "error: " + path("in/f02b.pcd") + ": "), 1U) << r.err;
  EXPECT_EQ(countLinesWith(r.err, "error: 1 of 4 frames failed"), 1U) << r.err;
  EXPECT_EQ(
      countLinesWith(r.err, "pcl_greenseg: 3 frames written, skipped 0 already done, 1 failed"), 1U)
      << r.err;
  EXPECT_EQ(linesOf(r.out).size(), 3U) << r.out;
}

TEST_F(BatchResume, ThreadsWriteWhatOneThreadWritesAndStillReportABadFrame) {
  copiesOfTheFixture(5);
  const std::string bytes = fileBytes(kFixture);
  std::ofstream(dir_ / "in" / "f03b.pcd", std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  const ToolRun one = run("pcl_greenseg", folderBatch());
  fs::rename(dir_ / "out", dir_ / "out_one");
  const ToolRun three = run("pcl_greenseg", folderBatch({"-threads", "3"}));
  EXPECT_EQ(one.status, 1) << one.err;
  EXPECT_EQ(three.status, 1) << three.err;
  const std::vector<std::string> names = namesIn(dir_ / "out_one");
  EXPECT_EQ(names.size(), 5U);
  EXPECT_EQ(namesIn(dir_ / "out"), names);
  for (const std::string& name : names)  // bit for bit: each thread has its own pipeline
    EXPECT_EQ(fileBytes(dir_ / "out" / name), fileBytes(dir_ / "out_one" / name)) << name;
  EXPECT_EQ(countLinesWith(three.err, "error: " + path("in/f03b.pcd") + ": "), 1U) << three.err;
  EXPECT_EQ(
      countLinesWith(three.err, "pcl_greenseg: 5 frames written, skipped 0 already done, 1 failed"),
      1U)
      << three.err;
  EXPECT_EQ(linesOf(three.out).size(), 5U) << three.out;  // one whole summary line a frame
  for (const std::string& line : linesOf(three.out))
    EXPECT_EQ(countLinesWith(line, ".pcd: "), 1U) << line;
}

TEST_F(BatchResume, ThreadsNeedAFolderAndAWholeNumber) {
  const ToolRun file = run("pcl_greenseg", {kFixture, path("o.pcd"), "-threads", "2"});
  EXPECT_EQ(file.status, 1);
  EXPECT_EQ(countLinesWith(file.err, "-threads goes with -input_dir"), 1U) << file.err;
  copiesOfTheFixture(1);
  const ToolRun zero = run("pcl_greenseg", folderBatch({"-threads", "0"}));
  EXPECT_EQ(zero.status, 1);
  EXPECT_EQ(countLinesWith(zero.err, "-threads '0' is not a whole number from 1 to 256"), 1U)
      << zero.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(BatchResume, SigintStopsAfterTheFrameInHandAndResumeFinishesTheRest) {
  copiesOfTheFixture(20);
  const ToolRun stopped = interruptWhenWritten(folderBatch(), dir_ / "out" / "f01.pcd", SIGINT);
  ASSERT_EQ(stopped.status, 130) << stopped.err;
  const std::vector<std::string> done = namesIn(dir_ / "out");
  ASSERT_GE(done.size(), 1U);
  ASSERT_LT(done.size(), 20U) << "the batch ended before the signal";
  // Exactly the first frames, each complete, nothing else: no temporary, no partial file.
  for (std::size_t k = 0; k < done.size(); ++k) {
    EXPECT_EQ(done[k], (k + 1 < 10 ? "f0" : "f") + std::to_string(k + 1) + ".pcd");
    EXPECT_TRUE(isComplete(dir_ / "out" / done[k])) << done[k];
  }
  const std::string summary = "pcl_greenseg: interrupted after " + std::to_string(done.size()) +
                              " of 20 frames (SIGINT); run again with -resume to finish";
  EXPECT_EQ(countLinesWith(stopped.err, summary), 1U) << stopped.err;
  EXPECT_EQ(linesOf(stopped.out).size(), done.size()) << stopped.out;

  std::vector<fs::file_time_type> written;
  for (const std::string& name : done) written.push_back(fs::last_write_time(dir_ / "out" / name));
  const ToolRun resumed = run("pcl_greenseg", folderBatch({"-resume"}));
  EXPECT_EQ(resumed.status, 0) << resumed.err;
  const std::string counts = "pcl_greenseg: " + std::to_string(20 - done.size()) +
                             " frames written, skipped " + std::to_string(done.size()) +
                             " already done, 0 failed";
  EXPECT_EQ(countLinesWith(resumed.err, counts), 1U) << resumed.err;
  EXPECT_EQ(countLinesWith(resumed.err, ": already done"), done.size()) << resumed.err;
  EXPECT_EQ(linesOf(resumed.out).size(), 20 - done.size()) << resumed.out;  // only new frames
  const std::vector<std::string> all = namesIn(dir_ / "out");
  ASSERT_EQ(all.size(), 20U);
  for (const std::string& name : all) EXPECT_TRUE(isComplete(dir_ / "out" / name)) << name;
  for (std::size_t k = 0; k < done.size(); ++k)
    EXPECT_EQ(fs::last_write_time(dir_ / "out" / done[k]), written[k]) << done[k] << " rewritten";
}

TEST_F(BatchResume, SigtermGivesStatus143AndLeavesOnlyCompleteOutputs) {
  copiesOfTheFixture(20);
  const ToolRun stopped = interruptWhenWritten(folderBatch({"-obstacles_dir", path("obs")}),
                                               dir_ / "obs" / "f01.pcd", SIGTERM);
  ASSERT_EQ(stopped.status, 143) << stopped.err;
  EXPECT_EQ(countLinesWith(stopped.err, "(SIGTERM); run again with -resume to finish"), 1U)
      << stopped.err;
  // A frame is both its outputs or neither.
  EXPECT_EQ(namesIn(dir_ / "out"), namesIn(dir_ / "obs"));
  EXPECT_LT(namesIn(dir_ / "out").size(), 20U);
  for (const char* folder : {"out", "obs"})
    for (const std::string& name : namesIn(dir_ / folder))
      EXPECT_TRUE(isComplete(dir_ / folder / name)) << folder << '/' << name;
}

TEST_F(BatchResume, ResumeRedoesIncompleteOutputsAndRemovesStaleTemporaries) {
  copiesOfTheFixture(4);
  fs::create_directories(dir_ / "out");
  ASSERT_EQ(
      run("pcl_greenseg", {path("in/f01.pcd"), path("out/f01.pcd"), "-transform", kLearn0Transform})
          .status,
      0);
  const auto f01_time = fs::last_write_time(dir_ / "out" / "f01.pcd");
  const std::string bytes = fileBytes(dir_ / "out" / "f01.pcd");
  // What a killed run leaves: a truncated output (another tool's partial copy), an empty one,
  // and temporaries of the atomic writer; a file that is not this batch's stays.
  std::ofstream(dir_ / "out" / "f02.pcd", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  std::ofstream(dir_ / "out" / "f03.pcd", std::ios::binary) << "";
  std::ofstream(dir_ / "out" / "f03.pcd.tmp.4242", std::ios::binary) << bytes;
  std::ofstream(dir_ / "out" / "f04.pcd.tmp.17", std::ios::binary) << bytes.substr(0, 100);
  std::ofstream(dir_ / "out" / "notes.txt.tmp.5") << "not ours";
  const ToolRun r = run("pcl_greenseg", folderBatch({"-resume"}));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(countLinesWith(r.err, "pcl_greenseg: removed 2 temporary files of an interrupted run"),
            1U)
      << r.err;
  EXPECT_EQ(
      countLinesWith(r.err, "pcl_greenseg: 3 frames written, skipped 1 already done, 0 failed"), 1U)
      << r.err;
  EXPECT_EQ(namesIn(dir_ / "out"), (std::vector<std::string>{"f01.pcd", "f02.pcd", "f03.pcd",
                                                             "f04.pcd", "notes.txt.tmp.5"}));
  for (const char* name : {"f01.pcd", "f02.pcd", "f03.pcd", "f04.pcd"})
    EXPECT_TRUE(isComplete(dir_ / "out" / name)) << name;
  EXPECT_EQ(fs::last_write_time(dir_ / "out" / "f01.pcd"), f01_time);
  EXPECT_EQ(fileBytes(dir_ / "out" / "f02.pcd"), bytes);  // the same frame, deterministic
}

TEST_F(BatchResume, ABadBagFrameIsReportedAndTheFramesAfterItAreWritten) {
  bag_test::writeFile(path("four.bag"), depthBag(4, {2}));
  const ToolRun r = run("pcl_greenseg", {"-bag", path("four.bag"), "-output_dir", path("out")});
  EXPECT_EQ(r.status, 1) << r.err;
  // Names follow the recording, the bad frame included: a resumed run meets the same names.
  EXPECT_EQ(namesIn(dir_ / "out"),
            (std::vector<std::string>{"frame_000000.pcd", "frame_000001.pcd", "frame_000003.pcd"}));
  for (const std::string& name : namesIn(dir_ / "out"))
    EXPECT_TRUE(isComplete(dir_ / "out" / name)) << name;
  EXPECT_EQ(countLinesWith(r.err, "pcl_greenseg: error: frame_000002.pcd: " + path("four.bag") +
                                      ": depth frame 2 "),
            1U)
      << r.err;
  EXPECT_EQ(countLinesWith(r.err, "rgb8"), 1U) << r.err;
  EXPECT_EQ(
      countLinesWith(r.err, "pcl_greenseg: 3 frames written, skipped 0 already done, 1 failed"), 1U)
      << r.err;
  EXPECT_EQ(countLinesWith(r.err, "error: 1 of 4 frames failed"), 1U) << r.err;
}

TEST_F(BatchResume, ADamagedBagKeepsEveryCompleteFrameBeforeTheDamage) {
  // Cut the real recording at several points: each run ends with one error line, every
  // output it leaves is complete, never a temporary; some cut keeps frame 0.
  const std::string bytes = fileBytes(kBag);
  bool kept_a_frame = false;
  for (std::size_t keep = bytes.size() - 1000; keep > bytes.size() / 2; keep -= bytes.size() / 8) {
    std::ofstream(path("cut.bag"), std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(keep));
    fs::remove_all(dir_ / "out");
    const ToolRun r =
        run("pcl_greenseg", {"-bag", path("cut.bag"), "-output_dir", path("out"), "-stride", "8"});
    EXPECT_EQ(r.status, 1) << keep << ": " << r.err;
    EXPECT_EQ(countLinesWith(r.err, "pcl_greenseg: error: "), 1U) << keep << ": " << r.err;
    for (const std::string& name : namesIn(dir_ / "out")) {
      EXPECT_TRUE(name == "frame_000000.pcd" || name == "frame_000001.pcd") << name;
      EXPECT_TRUE(isComplete(dir_ / "out" / name)) << keep << ": " << name;
    }
    kept_a_frame = kept_a_frame || fs::exists(dir_ / "out" / "frame_000000.pcd");
  }
  EXPECT_TRUE(kept_a_frame) << "no cut point left a whole first frame";
}

TEST_F(BatchResume, ResumeOnABagSkipsTheFramesDone) {
  const std::vector<std::string> args = {"-bag", kBag, "-output_dir", path("out"), "-stride", "8"};
  ASSERT_EQ(run("pcl_greenseg", args).status, 0);
  const auto frame0_time = fs::last_write_time(dir_ / "out" / "frame_000000.pcd");
  const std::string frame1 = fileBytes(dir_ / "out" / "frame_000001.pcd");
  fs::remove(dir_ / "out" / "frame_000001.pcd");
  std::ofstream(dir_ / "out" / "frame_000001.pcd.tmp.4242", std::ios::binary)
      << frame1.substr(0, 1000);
  std::vector<std::string> resume = args;
  resume.push_back("-resume");
  const ToolRun r = run("pcl_greenseg", resume);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(countLinesWith(r.err, "pcl_greenseg: removed 1 temporary files of an interrupted run"),
            1U)
      << r.err;
  EXPECT_EQ(countLinesWith(r.err, "frame_000000.pcd: already done"), 1U) << r.err;
  EXPECT_EQ(
      countLinesWith(r.err, "pcl_greenseg: 1 frames written, skipped 1 already done, 0 failed"), 1U)
      << r.err;
  EXPECT_EQ(namesIn(dir_ / "out"),
            (std::vector<std::string>{"frame_000000.pcd", "frame_000001.pcd"}));
  EXPECT_EQ(fs::last_write_time(dir_ / "out" / "frame_000000.pcd"), frame0_time);
  EXPECT_EQ(fileBytes(dir_ / "out" / "frame_000001.pcd"), frame1);
}

TEST_F(BatchResume, ResumeAndBatchFoldersAreCheckedBeforeAnyWork) {
  copiesOfTheFixture(1);
  const ToolRun same = run("pcl_greenseg", {"-input_dir", path("in"), "-output_dir", path("in")});
  EXPECT_TRUE(failedWithOneErrorLine(same));
  EXPECT_EQ(namesIn(dir_ / "in"), (std::vector<std::string>{"f01.pcd"}));
  const ToolRun obstacles = run("pcl_greenseg", folderBatch({"-obstacles_dir", path("out")}));
  EXPECT_TRUE(failedWithOneErrorLine(obstacles));
  const ToolRun single = run("pcl_greenseg", {path("in/f01.pcd"), path("one.pcd"), "-resume"});
  EXPECT_TRUE(failedWithOneErrorLine(single));
  EXPECT_FALSE(fs::exists(path("one.pcd")));
}

}  // namespace
}  // namespace pcl_greenseg::test
