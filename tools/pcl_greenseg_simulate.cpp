// pcl_greenseg_simulate: depth frames of a simulated greenhouse as a D435 on the robot sees
// them, with the exact label of every point, the poses and the calibration
// (docs/simulator.md).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "pcl_greenseg/io/parameters_io.h"
#include "pcl_greenseg/sim/scene_io.h"
#include "pcl_greenseg/sim/simulation.h"
#include "tool_common.h"

namespace gs = pcl_greenseg;
namespace sim = pcl_greenseg::sim;
namespace tools = pcl_greenseg::tools;

namespace {

constexpr const char* kTool = "pcl_greenseg_simulate";

const std::vector<tools::OptionSpec>& options() {
  static const std::vector<tools::OptionSpec> list = {
      {"-h", "", "print this help", ""},
      {"-output_dir", "D",
       "folder for frame_%06d.pcd, trajectory.txt, base_trajectory.txt, "
       "intrinsics.json, extrinsics.yaml, scene.yaml",
       ""},
      {"-trajectory", "corridor|rows|turn|change", "robot path (paper Sec. 5.1)", "corridor"},
      {"-solar", "8|10|12|14", "solar scenario of Table 1 (hour)", "12"},
      {"-frames", "N", "frames at 10 Hz", "300"},
      {"-seed", "S", "seed of noise, artefacts and motion (the geometry: layout_seed)", "1"},
      {"-scene", "F.yaml", "scene description (keys of -write_scene; missing keys default)", ""},
      {"-write_scene", "F.yaml", "write the scene (default, or -scene) with every key, and stop",
       ""},
      {"-resolution", "848x480|640x480|424x240", "D435 depth stream", "848x480"},
      {"-start_time", "s", "time on the trajectory of the first frame (its timestamp)", "0"},
      {"-quiet", "", "no summary line", ""},
  };
  return list;
}

bool wholeNumber(const tools::Arguments& arguments, const std::string& name, double fallback,
                 double lo, double hi, double& out, std::string& error) {
  out = fallback;
  const auto text = arguments.value(name);
  if (!text) return true;
  if (gs::parseNumber(*text, out) && out >= lo && out <= hi && out == std::floor(out)) return true;
  error = name + " '" + gs::printable(*text) + "' is not a whole number in [" +
          gs::formatNumber(lo) + ", " + gs::formatNumber(hi) + "]";
  return false;
}

int run(int argc, char** argv) {
  const auto& option_list = options();
  if (argc < 2 || tools::Arguments(argc, argv).has("-h")) {
    tools::printHelp(
        argc < 2 ? std::cerr : std::cout, kTool,
        "-output_dir D [-trajectory corridor|rows|turn|change] [-solar 8|10|12|14] "
        "[-frames N] [-seed S] [options]",
        "Ray-casts the depth frames of a D435 (848x480, 640x480 or 424x240, mounted at\n"
        "(0.4, 0, 0.5) m in base_link, 30 degrees down) on a robot driving through a\n"
        "Mediterranean greenhouse (paper Sec. 3.1.1), with quadratic depth noise,\n"
        "holes, flying pixels, multipath ghosts below the floor and glare scaled by\n"
        "the solar scenario, and writes every point with its exact label (1 ground,\n"
        "2 obstacle, 3 above, 4 noise, 0 invalid). See docs/simulator.md.",
        option_list);
    return argc < 2 ? 1 : 0;
  }
  std::vector<std::string> positional;
  std::string error;
  if (!tools::checkArguments(argc, argv, option_list, positional, error))
    return tools::fail(kTool, error);
  if (!positional.empty())
    return tools::fail(kTool, "unexpected argument '" + gs::printable(positional[0]) + "'");
  const tools::Arguments arguments(argc, argv);

  sim::SceneDescription scene;
  if (const auto path = arguments.value("-scene"))
    if (!sim::loadScene(*path, scene, error)) return tools::fail(kTool, error);
  if (const auto path = arguments.value("-write_scene")) {
    if (arguments.has("-output_dir"))
      return tools::fail(kTool, "-write_scene writes the scene only; run again with -output_dir");
    if (!sim::saveScene(*path, scene, error)) return tools::fail(kTool, error);
    return 0;
  }

  sim::SimulationOptions run_options;
  const auto kind =
      sim::Trajectory::kindFromString(arguments.value("-trajectory").value_or("corridor"));
  if (!kind)
    return tools::fail(kTool, "-trajectory '" + gs::printable(*arguments.value("-trajectory")) +
                                  "' is not corridor, rows, turn or change");
  run_options.trajectory = *kind;
  double hour = 12, frames = 300, seed = 1;
  if (!wholeNumber(arguments, "-solar", 12, 8, 14, hour, error) ||
      !wholeNumber(arguments, "-frames", 300, 1, 1e6, frames, error) ||
      !wholeNumber(arguments, "-seed", 1, 0, 9007199254740992.0, seed, error))
    return tools::fail(kTool, error);
  if (!sim::SolarScenario::fromHour(static_cast<int>(hour)))
    return tools::fail(kTool, "-solar '" + *arguments.value("-solar") + "' is not 8, 10, 12 or 14");
  run_options.solar_hour = static_cast<int>(hour);
  run_options.frames = static_cast<std::size_t>(frames);
  run_options.seed = static_cast<std::uint64_t>(seed);
  if (const auto text = arguments.value("-resolution"))
    if (!sim::D435Model::parseResolution(*text, run_options.resolution))
      return tools::fail(
          kTool, "-resolution '" + gs::printable(*text) + "' is not 848x480, 640x480 or 424x240");
  if (const auto text = arguments.value("-start_time"))
    if (!gs::parseNumber(*text, run_options.start_time) || run_options.start_time < 0.0)
      return tools::fail(kTool, "-start_time '" + gs::printable(*text) + "' is not a time >= 0");
  const auto output = arguments.value("-output_dir");
  if (!output) return tools::fail(kTool, "no -output_dir given (see -h)");

  const auto begin = std::chrono::steady_clock::now();
  const sim::Simulation simulation(scene, run_options);
  std::array<std::size_t, 5> totals{};
  const auto built = std::chrono::steady_clock::now();
  if (!simulation.run(*output, error, [&](std::size_t, const sim::FrameStats& stats) {
        for (std::size_t k = 0; k < totals.size(); ++k) totals[k] += stats.labels[k];
      }))
    return tools::fail(kTool, error);
  const auto end = std::chrono::steady_clock::now();
  if (!arguments.has("-quiet")) {
    const double build_s = std::chrono::duration<double>(built - begin).count();
    const double run_s = std::chrono::duration<double>(end - built).count();
    std::printf(
        "%s: %zu frames (%s, %s, solar %d:00) in %s: world %.2f s (%zu primitives), frames %.2f s "
        "(%.1f fps with writing); points invalid %zu ground %zu obstacle %zu above %zu noise %zu\n",
        kTool, run_options.frames, sim::Trajectory::toString(run_options.trajectory).c_str(),
        sim::D435Model::toString(run_options.resolution).c_str(), run_options.solar_hour,
        output->c_str(), build_s, simulation.world().primitives().size(), run_s,
        run_options.frames / run_s, totals[0], totals[1], totals[2], totals[3], totals[4]);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
