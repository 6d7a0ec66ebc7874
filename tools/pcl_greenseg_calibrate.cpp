// pcl_greenseg_calibrate: the camera's height, pitch and roll above the floor from frames
// in which the floor is visible, written as the extrinsics file the other tools read.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "depth_source.h"
#include "pcl_greenseg/calibration/mount_calibration.h"
#include "pcl_greenseg/io/parameters_io.h"
#include "tool_common.h"

namespace gs = pcl_greenseg;
namespace tools = pcl_greenseg::tools;

namespace {

constexpr const char* kTool = "pcl_greenseg_calibrate";
constexpr int kDefaultBagFrames = 10;

std::vector<tools::OptionSpec> options() {
  std::vector<tools::OptionSpec> list = {
      {"-h", "", "print this help", ""},
      {"-output", "F.yaml", "the extrinsics file (what pcl_greenseg -extrinsics_file reads)", ""},
      {"-input_dir", "D", "every .pcd of a folder, each frame calibrated alone (with -table)", ""},
      {"-table", "F.txt", "one line per frame of -input_dir (pcl_greenseg -extrinsics_table)", ""},
      {"-frames", "N", "with -bag: pool the first N depth frames",
       std::to_string(kDefaultBagFrames)},
      {"-x", "m", "camera forward offset in base_link (not observable)", "0"},
      {"-y", "m", "camera lateral offset in base_link (not observable)", "0"},
      {"-yaw", "deg", "camera yaw in base_link (not observable)", "0"},
      {"-height_guess", "m", "initial height above the floor", "0.5"},
      {"-pitch_guess", "deg", "initial pitch, > 0 looks down", "30"},
      {"-roll_guess", "deg", "initial roll", "0"},
      {"-band", "m", "half-width of the least-squares band around the floor", "0.02"},
      {"-min_floor_points", "n", "fewer floor points than this is no floor", "1000"},
      {"-json", "", "print the estimate as one JSON object (per frame) on stdout", ""},
  };
  // -rgb is colour: no use to a plane fit.
  for (const auto& option : tools::depthInputOptions())
    if (option.name != "-rgb") list.push_back(option);
  return tools::join(
      list, tools::stageParameterOptions(
                {"max_surface_height", "max_incline", "max_distance_filtered",
                 "min_distance_filtered", "distance_reference", "plane_method", "ransac_iterations",
                 "ransac_confidence", "ransac_seed", "plane_refinement_iterations",
                 "gpf_lpr_fraction", "gpf_seed_threshold", "gpf_iterations", "plane_max_samples"}));
}

/// `-name value` as a finite number, or `fallback` when absent.
bool numberOption(const tools::Arguments& arguments, const std::string& name, double fallback,
                  double& out, std::string& error) {
  out = fallback;
  const auto text = arguments.value(name);
  if (!text) return true;
  if (gs::parseNumber(*text, out)) return true;
  error = name + " '" + gs::printable(*text) + "' is not a finite number";
  return false;
}

/// `-name value` as a whole number >= 1, or `fallback` when absent.
bool countOption(const tools::Arguments& arguments, const std::string& name, double fallback,
                 double& out, std::string& error) {
  if (!numberOption(arguments, name, fallback, out, error)) return false;
  if (out >= 1.0 && out <= 1e9 && out == static_cast<double>(static_cast<long>(out))) return true;
  error = name + " '" + arguments.value(name).value_or("") + "' is not a whole number >= 1";
  return false;
}

/// Everything the command line says about the calibration itself (not its input).
bool configure(const tools::Arguments& arguments, gs::MountCalibration& calibration,
               std::string& error) {
  gs::GreenSegParameters parameters;
  if (!tools::parseParameterOptions(arguments, parameters, error)) return false;
  double x, y, yaw, height, pitch, roll, band, min_points;
  if (!numberOption(arguments, "-x", 0.0, x, error) ||
      !numberOption(arguments, "-y", 0.0, y, error) ||
      !numberOption(arguments, "-yaw", 0.0, yaw, error) ||
      !numberOption(arguments, "-height_guess", 0.5, height, error) ||
      !numberOption(arguments, "-pitch_guess", 30.0, pitch, error) ||
      !numberOption(arguments, "-roll_guess", 0.0, roll, error) ||
      !numberOption(arguments, "-band", 0.02, band, error) ||
      !countOption(arguments, "-min_floor_points", 1000.0, min_points, error))
    return false;
  if (!(band > 0.0)) {
    error = "-band must be positive";
    return false;
  }
  if (!(height > 0.0)) {
    error = "-height_guess must be positive: the camera is above the floor";
    return false;
  }
  if (!(std::abs(pitch) < 90.0)) {
    error = "-pitch_guess must lie strictly between -90 and 90 deg";
    return false;
  }
  calibration.setParameters(parameters);
  calibration.setUnobservable(x, y, yaw);
  calibration.setInitialGuess(height, pitch, roll);
  calibration.setRefitBand(band);
  calibration.setMinFloorPoints(static_cast<std::size_t>(min_points));
  return true;
}

/// A PCD frame, its x y z taken in the camera's optical frame. Its VIEWPOINT is ignored, as
/// pcl_greenseg ignores it when given the extrinsics this tool writes (PCL's own Kinect frames
/// carry a 180 deg turn about x there while their points are optical).
bool addPCD(const std::string& path, gs::MountCalibration& calibration, std::string& error) {
  tools::Frame frame;
  if (!tools::loadFrame(path, frame, error)) return false;
  calibration.addFrame(*frame.cloud);
  return true;
}

std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += '?';
    } else {
      out += c;
    }
  }
  return out + "\"";
}

/// Row-major [R|t], separated by `separator`.
std::string matrixText(const gs::Extrinsics& extrinsics, const std::string& separator) {
  std::string text;
  for (int row = 0; row < 3; ++row)
    for (int column = 0; column < 4; ++column) {
      if (!text.empty()) text += separator;
      text += gs::formatNumber(extrinsics.matrix()(row, column));
    }
  return text;
}

void printEstimate(const std::string& name, const gs::MountEstimate& e, bool json) {
  if (json) {
    const auto& n = e.floor_in_camera.normal;
    std::cout << "{\"name\":" << jsonString(name)
              << ",\"height_m\":" << gs::formatNumber(e.height_m)
              << ",\"pitch_deg\":" << gs::formatNumber(e.pitch_deg)
              << ",\"roll_deg\":" << gs::formatNumber(e.roll_deg)
              << ",\"floor_points\":" << e.floor_points
              << ",\"rms_m\":" << gs::formatNumber(e.rms_m) << ",\"frames\":" << e.frames
              << ",\"iterations\":" << e.iterations
              << ",\"converged\":" << (e.converged ? "true" : "false") << ",\"floor_in_camera\":["
              << gs::formatNumber(n.x()) << "," << gs::formatNumber(n.y()) << ","
              << gs::formatNumber(n.z()) << "," << gs::formatNumber(e.floor_in_camera.d)
              << "],\"matrix\":[" << matrixText(e.camera_to_base, ",") << "]}" << std::endl;
    return;
  }
  char line[256];
  std::snprintf(line, sizeof(line),
                "height %.1f mm, pitch %.3f deg, roll %.3f deg, %zu floor points, rms %.2f mm, "
                "%zu frame(s)%s",
                e.height_m * 1000.0, e.pitch_deg, e.roll_deg, e.floor_points, e.rms_m * 1000.0,
                e.frames, e.converged ? "" : " (not converged)");
  std::cout << name << ": " << line << std::endl;
}

/// -input_dir D -table F: each frame from the initial guess on its own; all or nothing.
int runTable(const tools::Arguments& arguments, const gs::MountCalibration& settings) {
  std::string error;
  const std::string input_dir = *arguments.value("-input_dir");
  const std::string table = *arguments.value("-table");
  std::vector<std::string> files;
  if (!tools::listPCDFiles(input_dir, files, error)) return tools::fail(kTool, error);
  if (files.empty()) return tools::fail(kTool, input_dir + ": no .pcd files");
  std::string text = "# camera optical frame -> base_link per frame, estimated from the floor by " +
                     std::string(kTool) +
                     "\n# frame  r00 r01 r02 tx  r10 r11 r12 ty  r20 r21 r22 tz\n";
  for (const std::string& file : files) {
    gs::MountCalibration calibration = settings;
    gs::MountEstimate estimate;
    if (!addPCD(file, calibration, error) || !calibration.estimate(estimate, error))
      return tools::fail(kTool, tools::baseName(file) + ": " + error);
    printEstimate(tools::baseName(file), estimate, arguments.has("-json"));
    text += tools::baseName(file) + " " + matrixText(estimate.camera_to_base, " ") + "\n";
  }
  if (!gs::writeTextFileAtomic(table, text, error)) return tools::fail(kTool, error);
  return 0;
}

/// A depth image or the first -frames N depth frames of a bag, pooled.
bool addDepthFrames(const tools::Arguments& arguments, gs::MountCalibration& calibration,
                    std::string& name, std::string& error) {
  double limit = kDefaultBagFrames;
  if (!countOption(arguments, "-frames", kDefaultBagFrames, limit, error)) return false;
  tools::DepthSource source;
  if (!source.open(arguments, error)) return false;
  tools::DepthCloud frame;
  while (calibration.frameCount() < static_cast<std::size_t>(limit) && source.next(frame, error)) {
    if (name.empty()) name = frame.name;
    calibration.addFrame(*frame.cloud);
  }
  if (!error.empty()) return false;
  if (calibration.frameCount() == 0) {
    error = "the input holds no depth frame";
    return false;
  }
  return true;
}

int run(int argc, char** argv) {
  const auto option_list = options();
  const std::string tool(kTool);
  const tools::ToolSpec spec{
      kTool,
      "frame.pcd [frame.pcd ...] -output extrinsics.yaml [options]\n       " + tool +
          " -depth F.png -intrinsics K -output extrinsics.yaml [options]\n       " + tool +
          " -bag F.bag [-frames N] -output extrinsics.yaml [options]\n       " + tool +
          " -input_dir D -table extrinsics.txt [options]",
      "Estimates the camera's height, pitch and roll above the floor from frames in its\n"
      "optical frame (a camera that did not move between them): base-stage floor fit\n"
      "(Eqs. 3-8) around the guessed mount, least-squares refit in a tight band, repeated\n"
      "from the new mount until the floor points stop changing. x, y and yaw cannot be\n"
      "seen from the floor and are taken from -x -y -yaw.",
      option_list,
      tools::kAnyFiles,
      1};
  std::vector<std::string> positional;
  if (const auto status = tools::parseCommandLine(spec, argc, argv, positional)) return *status;
  std::string error;
  const tools::Arguments arguments(argc, argv);
  gs::MountCalibration calibration;
  if (!configure(arguments, calibration, error)) return tools::fail(kTool, error);

  const bool depth = tools::hasDepthInput(arguments);
  if (arguments.has("-table") || arguments.has("-input_dir")) {
    if (!arguments.has("-table") || !arguments.has("-input_dir") || arguments.has("-output") ||
        depth || !positional.empty())
      return tools::fail(kTool, "table mode takes -input_dir D -table F and no other input");
    return runTable(arguments, calibration);
  }
  const auto output = arguments.value("-output");
  if (!output) return tools::fail(kTool, "no -output extrinsics.yaml given (see -h)");
  if (arguments.has("-frames") && !arguments.has("-bag"))
    return tools::fail(kTool, "-frames goes with -bag");
  std::string name;
  if (depth) {
    if (!positional.empty())
      return tools::fail(kTool, "give either .pcd frames or -depth / -bag, not both");
    if (!addDepthFrames(arguments, calibration, name, error)) return tools::fail(kTool, error);
  } else {
    if (positional.empty()) return tools::fail(kTool, "no input frame (see -h)");
    for (const std::string& file : positional)
      if (!addPCD(file, calibration, error)) return tools::fail(kTool, error);
    name = tools::baseName(positional.front());
  }
  if (calibration.frameCount() > 1)
    name += " (+" + std::to_string(calibration.frameCount() - 1) + " more)";
  gs::MountEstimate estimate;
  if (!calibration.estimate(estimate, error)) return tools::fail(kTool, error);
  if (!gs::saveExtrinsicsFile(*output, estimate.camera_to_base, error))
    return tools::fail(kTool, error);
  printEstimate(name, estimate, arguments.has("-json"));
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool(kTool, argc, argv, run); }
