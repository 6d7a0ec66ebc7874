// pcl_greenseg_soak: one pipeline per method fed a long stream of simulated D435 frames (all
// four trajectories), as a robot runs it for a shift: resident memory sampled every N frames,
// heap allocations per frame in the steady state, and every frame's labels compared with the
// labels the same frame got the first time it was seen.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "bench_memory.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"
#include "pcl_greenseg/sim/simulation.h"
#include "tool_common.h"

namespace gs = pcl_greenseg;
namespace tools = pcl_greenseg::tools;

namespace {

constexpr const char* kTool = "pcl_greenseg_soak";
constexpr const char* kAllMethods = "greenseg,base,column_scan,sac_plane,organized_multiplane";

std::vector<tools::OptionSpec> options() {
  return tools::join(
      {
          {"-h", "", "print this help", ""},
          {"-frames", "N", "frames per method", "10000"},
          {"-methods", "a,b,...", "methods to soak", kAllMethods},
          {"-pool", "P", "distinct frames rendered (P / 4 per trajectory), streamed in a loop",
           "40"},
          {"-sample", "N", "resident memory sampled every N frames", "100"},
          {"-resolution", "WxH", "848x480, 640x480 or 424x240", "640x480"},
      },
      tools::parameterOptions());
}

/// Resident set size of this process [bytes] (/proc/self/statm).
double residentBytes() {
  std::ifstream statm("/proc/self/statm");
  double pages = 0.0, resident = 0.0;
  statm >> pages >> resident;
  return resident * static_cast<double>(::sysconf(_SC_PAGESIZE));
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');) out.push_back(item);
  return out;
}

struct Pool {
  std::vector<pcl::PointCloud<pcl::PointXYZL>> frames;
  gs::Extrinsics mount;
};

Pool render(int size, gs::sim::D435Model::Resolution resolution) {
  Pool pool;
  const gs::sim::SceneDescription scene;
  const gs::sim::Trajectory::Kind kinds[] = {
      gs::sim::Trajectory::Kind::kCorridor, gs::sim::Trajectory::Kind::kRows,
      gs::sim::Trajectory::Kind::kTurn, gs::sim::Trajectory::Kind::kChange};
  for (const auto kind : kinds) {
    gs::sim::SimulationOptions options;
    options.trajectory = kind;
    options.frames = static_cast<std::size_t>(size / 4);
    options.resolution = resolution;
    const gs::sim::Simulation simulation(scene, options);
    pool.mount = simulation.mount();
    for (std::size_t i = 0; i < options.frames; ++i) {
      pool.frames.emplace_back();
      simulation.renderFrame(i, pool.frames.back());
    }
  }
  return pool;
}

int run(int argc, char** argv) {
  const tools::ToolSpec spec{
      kTool, "[options]",
      "Soaks one pipeline per method with a stream of simulated frames: RSS every -sample\n"
      "frames (growth after the first -sample frames), heap allocations per frame after\n"
      "them, and label changes against the first time each frame was seen. One line per\n"
      "method; exit status 1 when memory grew by more than 1 MiB or any label changed.",
      options(), 0};
  std::vector<std::string> positional;
  if (const auto status = tools::parseCommandLine(spec, argc, argv, positional)) return *status;
  const tools::Arguments arguments(argc, argv);
  std::string error;
  int frames = 10000, pool_size = 40, sample = 100;
  gs::GreenSegParameters parameters;
  gs::sim::D435Model::Resolution resolution = gs::sim::D435Model::Resolution::k640x480;
  if (!tools::parseCount(arguments, "-frames", 1, 100000000, frames, error) ||
      !tools::parseCount(arguments, "-pool", 4, 4000, pool_size, error) ||
      !tools::parseCount(arguments, "-sample", 1, 1000000, sample, error) ||
      !tools::parseParameterOptions(arguments, parameters, error))
    return tools::fail(kTool, error);
  if (const auto text = arguments.value("-resolution"))
    if (!gs::sim::D435Model::parseResolution(*text, resolution))
      return tools::fail(kTool, "-resolution '" + *text + "' is not 848x480, 640x480 or 424x240");
  std::vector<gs::Method> methods;
  for (const std::string& name : split(arguments.value("-methods").value_or(kAllMethods))) {
    gs::Method method = gs::Method::kGreenSeg;
    if (!gs::fromString(name, method))
      return tools::fail(kTool, "-methods: '" + name + "' is not one of " + gs::methodNames());
    methods.push_back(method);
  }
  const Pool pool = render(pool_size, resolution);
  std::cout << "pool: " << pool.frames.size() << " frames, " << pool.frames[0].width << "x"
            << pool.frames[0].height << "; heap counting "
            << (tools::heapCountingActive() ? "on" : "off") << std::endl;

  bool failed = false;
  for (const gs::Method method : methods) {
    gs::GreenSegPipeline pipeline(parameters, method);
    pipeline.setExtrinsics(pool.mount.cast<float>());
    gs::GreenSegResult result;
    std::vector<std::vector<std::uint8_t>> first(pool.frames.size());
    double rss_start = 0.0, rss_max = 0.0;
    std::uint64_t max_allocations = 0, changed_frames = 0;
    std::vector<double> ms;
    ms.reserve(static_cast<std::size_t>(frames));
    for (int k = 0; k < frames; ++k) {
      const std::size_t index = static_cast<std::size_t>(k) % pool.frames.size();
      const tools::HeapProbe probe;
      pipeline.compute(pool.frames[index], result);
      if (k >= sample) max_allocations = std::max(max_allocations, probe.allocations());
      ms.push_back(result.total_ms);
      std::vector<std::uint8_t>& seen = first[index];
      if (seen.empty()) {
        for (const auto& p : *result.cloud) seen.push_back(static_cast<std::uint8_t>(p.label));
      } else {
        bool same = seen.size() == result.cloud->size();
        for (std::size_t i = 0; same && i < seen.size(); ++i)
          same = seen[i] == (*result.cloud)[i].label;
        changed_frames += same ? 0 : 1;
      }
      if ((k + 1) % sample == 0) {
        const double rss = residentBytes();
        if (k + 1 == sample) rss_start = rss;
        rss_max = std::max(rss_max, rss);
      }
    }
    std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
    const double growth = rss_max - rss_start;
    const bool bad = growth > 1024.0 * 1024.0 || changed_frames > 0;
    failed = failed || bad;
    std::printf(
        "%s: %d frames, median %.1f ms, RSS after %d frames %.1f MiB, largest later %.1f "
        "MiB (growth %.3f MiB), allocations per frame after %d frames: at most %llu, "
        "frames whose labels changed: %llu%s\n",
        gs::toString(method).c_str(), frames, ms[ms.size() / 2], sample, rss_start / 1048576.0,
        rss_max / 1048576.0, growth / 1048576.0, sample,
        static_cast<unsigned long long>(max_allocations),
        static_cast<unsigned long long>(changed_frames), bad ? "  FAILED" : "");
    std::fflush(stdout);
  }
  return failed ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
