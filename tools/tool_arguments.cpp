#include "tool_arguments.h"

#include <signal.h>

#include <algorithm>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <pcl/console/print.h>

#include "pcl_greenseg/common/process_heap.h"
#include "pcl_greenseg/io/parameters_io.h"
#include "tool_outputs.h"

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
    "components, density, raised rule: docs/profiles.md); -config and the flags below go on top",
    "paper"};

const OptionSpec kRealTimeOption{
    "-realtime", "",
    "the real-time path on top of the profile: -search box -decimation 2 "
    "-decimation_boundary 1 -box_reject_passes 2 (README \"Real time\"); -config and the flags "
    "go on top",
    ""};

}  // namespace

std::vector<OptionSpec> parameterOptions(const GreenSegParameters& defaults) {
  std::vector<OptionSpec> options{
      kProfileOption,
      kRealTimeOption,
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
  if (arguments.has("-realtime")) parameters = realTimeParameters(parameters);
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

OptionSpec outputFormatOption() {
  return {"-output_format", "binary_compressed|binary",
          "DATA of the PCD files written: LZF-compressed, or as the points lie in memory "
          "(2.4-3.9x larger files, a streamed frame 1.2-1.6x faster from file to file)",
          encodingName(PCDEncoding::kBinaryCompressed)};
}

bool parseOutputFormat(const Arguments& arguments, PCDEncoding& encoding, std::string& error) {
  const auto text = arguments.value("-output_format");
  if (!text || parseEncoding(*text, encoding)) return true;
  error = "-output_format '" + *text + "' is not one of binary_compressed, binary";
  return false;
}

std::optional<int> parseCommandLine(const ToolSpec& spec, int argc, char** argv,
                                    std::vector<std::string>& files) {
  const bool too_few = argc - 1 < spec.min_arguments;
  if (too_few || Arguments(argc, argv).has("-h")) {
    printHelp(std::cout, spec.name, spec.synopsis, spec.description, spec.options);
    return too_few ? 1 : 0;
  }
  std::string error;
  if (!checkArguments(argc, argv, spec.options, files, error)) return fail(spec.name, error);
  if (spec.files != kAnyFiles && files.size() != spec.files) {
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
  pcl_greenseg::prepareProcessHeap();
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

}  // namespace pcl_greenseg::tools
