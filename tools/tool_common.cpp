#include "tool_common.h"

#include <signal.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>

#include "pcl_greenseg/parameters_io.h"

namespace pcl_greenseg::tools {

void printHelp(std::ostream& out, const std::string& tool, const std::string& synopsis,
               const std::string& description, const std::vector<OptionSpec>& options) {
  out << "Syntax is: " << tool << ' ' << synopsis << '\n';
  if (!description.empty()) out << description << '\n';
  out << "where options are:\n";
  std::size_t width = 0;
  for (const OptionSpec& o : options)
    width = std::max(width, o.name.size() + (o.value.empty() ? 0 : o.value.size() + 3));
  for (const OptionSpec& o : options) {
    std::string head = o.name + (o.value.empty() ? "" : " <" + o.value + ">");
    head.resize(width, ' ');
    out << "  " << head << "  " << o.help;
    if (!o.default_value.empty()) out << " (default: " << o.default_value << ')';
    out << '\n';
  }
}

bool checkArguments(int argc, const char* const* argv, const std::vector<OptionSpec>& options,
                    std::vector<std::string>& positional, std::string& error) {
  positional.clear();
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.size() < 2 || arg[0] != '-') {
      positional.push_back(arg);
      continue;
    }
    const auto spec = std::find_if(options.begin(), options.end(),
                                   [&](const OptionSpec& o) { return o.name == arg; });
    if (spec == options.end()) {
      error = "unknown option " + arg + " (see -h)";
      return false;
    }
    if (spec->value.empty()) continue;
    if (i + 1 >= argc) {
      error = "option " + arg + " needs a value <" + spec->value + ">";
      return false;
    }
    ++i;
  }
  return true;
}

int fail(const std::string& tool, const std::string& message) {
  // Messages may quote bytes of a hostile file: a NUL or newline must not break the line.
  std::string line;
  for (const char c : message) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte != 0x7f) {
      line += c;
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\x%02x", byte);
      line += escaped;
    }
  }
  std::cerr << tool << ": error: " << line << '\n';
  return 1;
}

std::optional<std::string> Arguments::value(const std::string& name) const {
  // The last occurrence wins, as with pcl::console::parse_argument.
  std::optional<std::string> found;
  for (int k = 1; k + 1 < argc_; ++k)
    if (name == argv_[k]) found = argv_[k + 1];
  return found;
}

bool Arguments::has(const std::string& name) const {
  for (int k = 1; k < argc_; ++k)
    if (name == argv_[k]) return true;
  return false;
}

std::vector<OptionSpec> join(std::vector<OptionSpec> first, const std::vector<OptionSpec>& second) {
  first.insert(first.end(), second.begin(), second.end());
  return first;
}

namespace {

std::vector<YamlEntry> defaultParameterEntries() {
  std::vector<YamlEntry> entries;
  std::string ignored;
  parseFlatYaml(toYaml(GreenSegParameters()), entries, ignored);
  return entries;
}

bool plainToken(const std::string& text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.' || c == '-' ||
           c == '+';
  });
}

}  // namespace

namespace {

const OptionSpec kProfileOption{
    "-profile", "paper|field",
    "start from a parameter set: paper (Table 2, Eqs. 17-21) or field (max_step, halo, "
    "components); -config and the flags below go on top",
    "paper"};

}  // namespace

std::vector<OptionSpec> parameterOptions(const GreenSegParameters& defaults) {
  std::vector<OptionSpec> options{
      kProfileOption,
      {"-config", "F.yaml",
       "parameters from a YAML file (the keys below), applied before the flags", ""}};
  std::vector<YamlEntry> entries;
  std::string ignored;
  parseFlatYaml(toYaml(defaults), entries, ignored);
  for (const auto& entry : entries)
    options.push_back({"-" + entry.key, "value", "parameter " + entry.key,
                       entry.values.empty() ? std::string() : entry.values.front()});
  return options;
}

bool parseParameterOptions(const Arguments& arguments, GreenSegParameters& parameters,
                           std::string& error) {
  if (const auto profile = arguments.value("-profile")) {
    Profile chosen = Profile::kPaper;
    if (!fromString(*profile, chosen)) {
      error = "option -profile '" + printable(*profile) + "': expected paper or field";
      return false;
    }
    parameters = profileParameters(chosen);
  }
  if (const auto config = arguments.value("-config")) {
    if (!loadParameters(*config, parameters, error)) return false;
  }
  std::string yaml;
  for (const auto& entry : defaultParameterEntries()) {
    const auto value = arguments.value("-" + entry.key);
    if (!value) continue;
    if (!plainToken(*value)) {
      error = "option -" + entry.key + " '" + *value + "' is not a number or a name";
      return false;
    }
    yaml += entry.key + ": " + *value + "\n";
  }
  if (yaml.empty()) return true;
  if (!parseParameters(yaml, parameters, error)) {
    error = "command-line parameters: " + error;
    return false;
  }
  return true;
}

std::vector<OptionSpec> extrinsicsOptions() {
  return {
      {"-transform", "m00,...,m23",
       "camera -> base_link, 12 numbers row-major [R|t], p_base = R p + t", ""},
      {"-extrinsics", "x,y,z,roll,pitch,yaw",
       "camera pose in base_link (m, deg; pitch > 0 looks down)", ""},
      {"-extrinsics_file", "F", "the same as YAML/JSON (matrix: [12], or x y z roll pitch yaw)",
       ""},
      {"-extrinsics_table", "F", "per input file name: name r00 r01 r02 tx ... r22 tz", ""},
  };
}

bool ExtrinsicsSource::lookup(const std::string& path, std::optional<Extrinsics>& out,
                              std::string& error) const {
  if (!use_table) {
    out = fixed;
    return true;
  }
  const auto found = table.find(baseName(path));
  if (found == table.end()) {
    error = baseName(path) + ": no entry in the extrinsics table";
    return false;
  }
  out = found->second;
  return true;
}

bool parseExtrinsicsOptions(const Arguments& arguments, ExtrinsicsSource& source,
                            std::string& error) {
  int given = 0;
  for (const auto& option : extrinsicsOptions()) given += arguments.has(option.name) ? 1 : 0;
  if (given > 1) {
    error = "give at most one of -transform, -extrinsics, -extrinsics_file, -extrinsics_table";
    return false;
  }
  Extrinsics extrinsics;
  if (const auto text = arguments.value("-transform")) {
    if (!parseTransform(*text, extrinsics, error)) return false;
    source.fixed = extrinsics;
  } else if (const auto text = arguments.value("-extrinsics")) {
    if (!parseXyzRpy(*text, extrinsics, error)) return false;
    source.fixed = extrinsics;
  } else if (const auto path = arguments.value("-extrinsics_file")) {
    if (!loadExtrinsicsFile(*path, extrinsics, error)) return false;
    source.fixed = extrinsics;
  } else if (const auto path = arguments.value("-extrinsics_table")) {
    if (!loadExtrinsicsTable(*path, source.table, error)) return false;
    source.use_table = true;
  }
  return true;
}

OptionSpec labelSchemeOption() {
  return {"-label_scheme", "greenseg|reference|groundfloor",
          "label numbering: this project's, the authors' Python one, or Intel's", "greenseg"};
}

bool parseCount(const Arguments& arguments, const std::string& name, int min, int max, int& out,
                std::string& error) {
  const auto text = arguments.value(name);
  if (!text) return true;
  double value = 0.0;
  if (!parseNumber(*text, value) || value < min || value > max || value != std::floor(value)) {
    error = name + " '" + *text + "' is not a whole number from " + std::to_string(min) + " to " +
            std::to_string(max);
    return false;
  }
  out = static_cast<int>(value);
  return true;
}

bool parseLabelScheme(const Arguments& arguments, LabelScheme& scheme, std::string& error) {
  const auto text = arguments.value("-label_scheme");
  if (!text) return true;
  const auto parsed = labelSchemeFromString(*text);
  if (!parsed) {
    error = "-label_scheme '" + *text + "' is not one of greenseg, reference, groundfloor";
    return false;
  }
  scheme = *parsed;
  return true;
}

bool loadFrame(const std::string& path, Frame& frame, std::string& error, bool verbose) {
  const auto start = std::chrono::steady_clock::now();
  if (!loadPCD(path, frame.pcd, error)) return false;
  if (!toXYZL(frame.pcd.blob, *frame.cloud, error)) {
    error = path + ": " + error;
    return false;
  }
  frame.cloud->sensor_origin_ = frame.pcd.sensor_origin;
  frame.cloud->sensor_orientation_ = frame.pcd.sensor_orientation;
  frame.load_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (verbose) {
    std::fprintf(stderr, "Loading %s [done, %.0f ms : %zu points]\n", path.c_str(), frame.load_ms,
                 frame.cloud->size());
  }
  return true;
}

std::optional<Eigen::Isometry3f> viewpointPose(const PCDCloud& pcd) {
  const bool identity =
      pcd.sensor_origin.head<3>().isZero() &&
      pcd.sensor_orientation.coeffs().isApprox(Eigen::Quaternionf::Identity().coeffs());
  if (identity) return std::nullopt;
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.linear() = pcd.sensor_orientation.normalized().toRotationMatrix();
  pose.translation() = pcd.sensor_origin.head<3>();
  return pose;
}

template <typename PointT>
bool saveCloud(const std::string& path, const pcl::PointCloud<PointT>& cloud, std::string& error) {
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  return savePCDAtomic(path, blob, cloud.sensor_origin_, cloud.sensor_orientation_, error);
}

template bool saveCloud<PointGreenSeg>(const std::string&, const pcl::PointCloud<PointGreenSeg>&,
                                       std::string&);
template bool saveCloud<pcl::PointXYZ>(const std::string&, const pcl::PointCloud<pcl::PointXYZ>&,
                                       std::string&);
template bool saveCloud<pcl::PointXYZRGB>(const std::string&,
                                          const pcl::PointCloud<pcl::PointXYZRGB>&, std::string&);
template bool saveCloud<pcl::PointXYZL>(const std::string&, const pcl::PointCloud<pcl::PointXYZL>&,
                                        std::string&);

bool listPCDFiles(const std::string& folder, std::vector<std::string>& files, std::string& error) {
  files.clear();
  std::error_code code;
  if (!std::filesystem::is_directory(folder, code)) {
    error = folder + ": not a readable folder";
    return false;
  }
  for (std::filesystem::directory_iterator it(folder, code), end; !code && it != end;
       it.increment(code)) {
    if (it->path().extension() == ".pcd" && it->is_regular_file(code))
      files.push_back(it->path().string());
  }
  if (code) {
    error = folder + ": " + code.message();
    return false;
  }
  std::sort(files.begin(), files.end());
  return true;
}

std::string baseName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

std::string joinPath(const std::string& folder, const std::string& name) {
  return (std::filesystem::path(folder) / name).string();
}

bool ensureFolder(const std::string& folder, std::string& error) {
  std::error_code code;
  std::filesystem::create_directories(folder, code);
  if (code || !std::filesystem::is_directory(folder, code)) {
    error = folder + ": cannot create the output folder";
    return false;
  }
  return true;
}

namespace {

volatile std::sig_atomic_t g_interrupt_signal = 0;

extern "C" void onInterrupt(int number) {
  if (g_interrupt_signal != 0) {  // asked twice: stop now (a temporary may stay; -resume cleans)
    std::signal(number, SIG_DFL);
    std::raise(number);
    return;
  }
  g_interrupt_signal = number;
}

bool allDigits(const std::string& text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isdigit(static_cast<unsigned char>(c)) != 0;
  });
}

}  // namespace

void installInterruptHandler() {
  struct sigaction action {};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // a write in progress completes instead of failing with EINTR
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int interruptSignal() { return static_cast<int>(g_interrupt_signal); }

int interrupted(const std::string& tool, std::size_t done, std::size_t total) {
  std::cerr << tool << ": interrupted after " << done
            << (total > 0 ? " of " + std::to_string(total) : std::string()) << " frames ("
            << (interruptSignal() == SIGTERM ? "SIGTERM" : "SIGINT")
            << "); run again with -resume to finish" << std::endl;
  return 128 + interruptSignal();
}

bool isCompleteOutput(const std::string& path) {
  PCDCloud cloud;
  std::string ignored;
  return loadPCD(path, cloud, ignored);
}

std::size_t removeStaleTemporaries(const std::string& folder,
                                   const std::function<bool(const std::string&)>& is_output) {
  std::size_t removed = 0;
  std::error_code code;
  for (std::filesystem::directory_iterator it(folder, code), end; !code && it != end;
       it.increment(code)) {
    // writeFileAtomic (pcd_io.cpp) names its temporary "<path>.tmp.<pid>".
    const std::string name = it->path().filename().string();
    const auto mark = name.rfind(".tmp.");
    if (mark == std::string::npos || !allDigits(name.substr(mark + 5)) ||
        !is_output(name.substr(0, mark)) || !it->is_regular_file(code))
      continue;
    std::error_code ignored;
    if (std::filesystem::remove(it->path(), ignored)) ++removed;
  }
  return removed;
}

bool sameFolder(const std::string& a, const std::string& b) {
  std::error_code code;
  return std::filesystem::equivalent(a, b, code) && !code;
}

std::optional<int> parseCommandLine(const ToolSpec& spec, int argc, char** argv,
                                    std::vector<std::string>& files) {
  if (argc < 2 || Arguments(argc, argv).has("-h")) {
    printHelp(std::cout, spec.name, spec.synopsis, spec.description, spec.options);
    return argc < 2 ? 1 : 0;
  }
  std::string error;
  if (!checkArguments(argc, argv, spec.options, files, error)) return fail(spec.name, error);
  if (files.size() != spec.files) {
    return fail(spec.name, "need " + std::to_string(spec.files) + " file names, got " +
                               std::to_string(files.size()) + " (see -h)");
  }
  return std::nullopt;
}

int runTool(const std::string& tool, int argc, char** argv, int (*run)(int, char**)) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // our errors are one line each
  // Past a file-size limit (ulimit -f) write() then fails with EFBIG and the error path
  // removes the temporary, instead of SIGXFSZ killing the tool mid-write.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    return fail(tool, e.what());
  } catch (...) {
    return fail(tool, "unexpected exception");
  }
}

std::vector<OptionSpec> stageParameterOptions(const std::vector<std::string>& keys) {
  const std::vector<OptionSpec> all = parameterOptions();
  std::vector<OptionSpec> options{
      kProfileOption,
      {"-config", "F.yaml",
       "parameters from a YAML file (any pcl_greenseg keys; this stage reads those below)", ""}};
  for (const std::string& key : keys) {
    const auto found = std::find_if(all.begin(), all.end(),
                                    [&](const OptionSpec& o) { return o.name == "-" + key; });
    if (found == all.end()) throw std::logic_error("no parameter " + key);
    options.push_back(*found);
  }
  return options;
}

void setFramePose(GreenSegPipeline& pipeline, const Frame& frame,
                  const std::optional<Extrinsics>& extrinsics) {
  pipeline.clearExtrinsics();  // a batch reuses one pipeline: no pose from the last frame
  pipeline.clearCameraPose();
  if (extrinsics) {
    pipeline.setExtrinsics(extrinsics->cast<float>());
    return;
  }
  // A cloud already in base_link, as this project's tools write it: camera in VIEWPOINT.
  if (const auto pose = viewpointPose(frame.pcd)) pipeline.setCameraPose(*pose);
}

namespace {

std::string fieldList(const pcl::PCLPointCloud2& blob) {
  std::string names;
  for (const auto& field : blob.fields) names += (names.empty() ? "" : " ") + field.name;
  return names.empty() ? "none" : names;
}

/// Checks the PointGreenSeg fields of `blob` and returns the names of those present.
bool checkStageFields(const std::string& path, const pcl::PCLPointCloud2& blob,
                      const std::vector<std::string>& required, std::set<std::string>& present,
                      std::string& error) {
  const std::vector<pcl::PCLPointField> expected = pcl::getFields<PointGreenSeg>();
  for (const auto& field : blob.fields) {
    const auto spec =
        std::find_if(expected.begin(), expected.end(),
                     [&](const pcl::PCLPointField& e) { return e.name == field.name; });
    if (spec == expected.end()) continue;  // other fields (rgba, ...) are not read
    if (field.datatype != spec->datatype || field.count != 1) {
      error = path + ": field '" + field.name + "' is not a single " +
              (spec->datatype == pcl::PCLPointField::FLOAT32 ? "float32" : "uint32") +
              " as a PointGreenSeg cloud has it";
      return false;
    }
    present.insert(field.name);
  }
  std::vector<std::string> needed = {"x", "y", "z", "label"};
  needed.insert(needed.end(), required.begin(), required.end());
  for (const std::string& name : needed) {
    if (present.count(name) == 0) {
      error = path + ": no field '" + name + "' (fields: " + fieldList(blob) +
              "): not an intermediate of the pcl_greenseg stage tools";
      return false;
    }
  }
  return true;
}

}  // namespace

bool loadStageCloud(const std::string& path, const std::vector<std::string>& required,
                    GreenSegResult& stage, std::string& error, bool verbose) {
  const auto start = std::chrono::steady_clock::now();
  PCDCloud pcd;
  std::set<std::string> present;
  if (!loadPCD(path, pcd, error) || !checkStageFields(path, pcd.blob, required, present, error))
    return false;
  pcl::PointCloud<PointGreenSeg> cloud;
  fromBlob(pcd.blob, cloud);
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  const auto absent = [&](const char* name) { return present.count(name) == 0; };

  stage = GreenSegResult();
  const std::size_t n = cloud.size();
  stage.cloud->resize(n);
  stage.normals->resize(n);
  stage.rho.assign(n, kNaN);
  stage.neighbours.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const PointGreenSeg& in = cloud[i];
    if (in.label >= kNumLabels) {
      error = path + ": point " + std::to_string(i) + " has label " + std::to_string(in.label) +
              ", not one of the greenseg scheme's 0..4 (intermediates use -label_scheme greenseg)";
      return false;
    }
    auto& point = (*stage.cloud)[i];
    point.getVector3fMap() = in.getVector3fMap();
    point.label = in.label;
    auto& normal = (*stage.normals)[i];
    normal.normal_x = absent("normal_x") ? kNaN : in.normal_x;
    normal.normal_y = absent("normal_y") ? kNaN : in.normal_y;
    normal.normal_z = absent("normal_z") ? kNaN : in.normal_z;
    normal.curvature = absent("kappa") ? kNaN : in.kappa;
    if (!absent("rho")) stage.rho[i] = in.rho;
    if (!absent("neighbours")) stage.neighbours[i] = in.neighbours;
  }
  for (auto* part : {&stage.cloud->header, &stage.normals->header}) *part = pcd.blob.header;
  stage.cloud->width = stage.normals->width = cloud.width;
  stage.cloud->height = stage.normals->height = cloud.height;
  stage.cloud->is_dense = cloud.is_dense;
  stage.cloud->sensor_origin_ = pcd.sensor_origin;
  stage.cloud->sensor_orientation_ = pcd.sensor_orientation;
  if (verbose) {
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "Loading %s [done, %.0f ms : %zu points]\n", path.c_str(), ms, n);
  }
  return true;
}

pcl::IndicesPtr finitePointsWithLabel(const pcl::PointCloud<pcl::PointXYZL>& cloud, Label label) {
  auto indices = pcl::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud[i].label == toValue(label) && cloud[i].getVector3fMap().allFinite())
      indices->push_back(static_cast<pcl::index_t>(i));
  return indices;
}

pcl::IndicesPtr labelledPoints(const pcl::PointCloud<pcl::PointXYZL>& cloud) {
  auto indices = pcl::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud[i].label != toValue(Label::kUnknown) && cloud[i].getVector3fMap().allFinite())
      indices->push_back(static_cast<pcl::index_t>(i));
  return indices;
}

OptionSpec planeOption(const std::string& default_text) {
  return {"-plane", "a,b,c,d",
          "ground plane a x + b y + c z + d = 0 (Eq. 3), as a stage printed it", default_text};
}

bool resolvePlane(const Arguments& arguments, const pcl::PointCloud<pcl::PointXYZL>& cloud,
                  const pcl::Indices& ground, std::optional<GroundPlane>& plane,
                  std::string& error) {
  plane.reset();
  const auto text = arguments.value("-plane");
  if (!text) {
    GroundPlane fitted;
    if (fitPlaneLeastSquares(cloud, ground, fitted)) plane = fitted;  // Eq. 7
    return true;
  }
  std::vector<float> values;
  std::stringstream stream(*text);
  for (std::string token; std::getline(stream, token, ',');) {
    double value = 0.0;
    if (!parseNumber(token, value) || !std::isfinite(static_cast<float>(value))) {
      values.clear();
      break;
    }
    values.push_back(static_cast<float>(value));
  }
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  if (values.size() == 4) normal = Eigen::Vector3f(values[0], values[1], values[2]);
  const float norm = normal.norm();
  if (values.size() != 4 || !(norm > 0.0F) || !std::isfinite(norm) || text->back() == ',') {
    error = "-plane '" + *text + "' is not 4 finite numbers a,b,c,d with (a,b,c) != 0";
    return false;
  }
  GroundPlane given;
  given.normal = normal;
  given.d = values[3];
  // A unit normal as printed by the stage tools is taken bit for bit; others are normalised.
  if (std::abs(norm - 1.0F) > 1e-6F) {
    given.normal /= norm;
    given.d /= norm;
  }
  if (given.normal.z() < 0.0F) {
    given.normal = -given.normal;
    given.d = -given.d;
  }
  plane = given;
  return true;
}

std::string formatPlane(const GroundPlane& plane) {
  char text[128];
  std::snprintf(text, sizeof(text), "%.9g,%.9g,%.9g,%.9g", plane.normal.x(), plane.normal.y(),
                plane.normal.z(), plane.d);
  return text;
}

std::vector<OptionSpec> filterOutputOptions(bool with_negative) {
  std::vector<OptionSpec> options;
  if (with_negative) {
    options.push_back({"-negative", "",
                       "write the tested points that fail instead of those that pass (points "
                       "without a local surface fail both ways)",
                       ""});
  }
  options.push_back({"-keep_organized", "",
                     "write every point in its slot, removed ones with NaN x y z and their other "
                     "fields kept; untested points stay unchanged (else only kept points)",
                     ""});
  return options;
}

std::string filterModesHelp() {
  return "Like pcl::PassThrough with setIndices, only the label-1 points with finite x y z are\n"
         "tested; points without a local surface (NaN) never pass, nor fail under -negative.\n"
         "Output: the passing points with all their fields; with -keep_organized every slot,\n"
         "tested points that fail get NaN x y z, untested points (label != 1) stay as they are.";
}

pcl::PointCloud<PointGreenSeg> filterOutput(const pcl::PointCloud<PointGreenSeg>& cloud,
                                            const pcl::Indices& kept, const pcl::Indices& removed,
                                            bool keep_organized) {
  pcl::PointCloud<PointGreenSeg> output;
  if (!keep_organized) {
    output.is_dense = true;
    pcl::copyPointCloud(cloud, kept, output);
    return output;
  }
  // As pcl::FilterIndices: only x y z of the removed points are overwritten.
  output = cloud;
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  for (const auto i : removed) output[i].x = output[i].y = output[i].z = kNaN;
  output.is_dense = false;
  return output;
}

std::size_t countWithSurface(const GreenSegResult& stage, const pcl::Indices& indices) {
  std::size_t count = 0;
  for (const auto i : indices) {
    const pcl::Normal& m = (*stage.normals)[static_cast<std::size_t>(i)];
    count += std::isfinite(m.normal_x) && std::isfinite(m.normal_y) && std::isfinite(m.normal_z) &&
                     std::isfinite(m.curvature)
                 ? 1
                 : 0;
  }
  return count;
}

std::string missingSurfaceHint(std::size_t tested, std::size_t with_surface) {
  if (tested == 0 || with_surface > 0) return "";
  return "; none of them has a local surface: run pcl_greenseg_local_surface first";
}

pcl::Indices complementOf(const pcl::Indices& all, const pcl::Indices& subset) {
  pcl::Indices rest;
  std::set_difference(all.begin(), all.end(), subset.begin(), subset.end(),
                      std::back_inserter(rest));
  return rest;
}

std::optional<int> readStageInput(const ToolSpec& spec, int argc, char** argv,
                                  const std::vector<std::string>& required, PlaneUse plane_use,
                                  StageInput& input) {
  if (const auto status = parseCommandLine(spec, argc, argv, input.files)) return status;
  input.arguments = Arguments(argc, argv);
  std::string error;
  if (!parseParameterOptions(input.arguments, input.parameters, error) ||
      !loadStageCloud(input.files[0], required, input.stage, error))
    return fail(spec.name, error);
  input.ground = finitePointsWithLabel(*input.stage.cloud, Label::kGround);
  if (plane_use == PlaneUse::kNone) return std::nullopt;
  if (!resolvePlane(input.arguments, *input.stage.cloud, *input.ground, input.plane, error))
    return fail(spec.name, error);
  if (plane_use == PlaneUse::kRequired && !input.plane && !input.ground->empty())
    return fail(spec.name, "the label-1 points have no unique plane: give -plane a,b,c,d");
  return std::nullopt;
}

int runFilterTool(const ToolSpec& spec, int argc, char** argv, PlaneUse plane_use,
                  NormalPredicateFilter<pcl::PointXYZL>& filter,
                  const std::function<void(const StageInput&)>& setup) {
  StageInput input;
  if (const auto status = readStageInput(
          spec, argc, argv, {"normal_x", "normal_y", "normal_z", "kappa"}, plane_use, input))
    return *status;
  setup(input);
  const bool negative = input.arguments.has("-negative");
  filter.setInputCloud(input.stage.cloud);
  filter.setIndices(input.ground);
  filter.setInputNormals(input.stage.normals);
  filter.setNegative(negative);
  pcl::Indices kept;
  filter.filter(kept);
  const pcl::Indices removed = complementOf(*input.ground, kept);
  const auto output = filterOutput(input.stage.toGreenSegCloud(), kept, removed,
                                   input.arguments.has("-keep_organized"));
  std::string error;
  if (!saveCloud(input.files[1], output, error)) return fail(spec.name, error);
  if (input.plane) std::cout << "plane: -plane " << formatPlane(*input.plane) << std::endl;
  std::cout << baseName(input.files[0]) << ": " << input.ground->size() << " tested (label 1), "
            << kept.size() << (negative ? " failed" : " passed") << ", " << removed.size()
            << " removed; wrote " << output.size() << " points"
            << missingSurfaceHint(input.ground->size(),
                                  countWithSurface(input.stage, *input.ground))
            << std::endl;
  return 0;
}

}  // namespace pcl_greenseg::tools
