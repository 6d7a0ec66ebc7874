#include "tool_common.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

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
  std::cerr << tool << ": error: " << message << '\n';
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

std::vector<OptionSpec> parameterOptions(const GreenSegParameters& defaults) {
  std::vector<OptionSpec> options{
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
  if (!toXYZL(frame.pcd.blob, *frame.cloud, error)) return false;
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

}  // namespace pcl_greenseg::tools
