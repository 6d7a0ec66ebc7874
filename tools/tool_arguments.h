#pragma once

// Command-line parsing of the pcl_greenseg tools: options described once for the help text
// and the typo check, the parameters of Table 2 as flags, extrinsics, counts, label schemes.

#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/pcd_io.h"

namespace pcl_greenseg::tools {

/// One command-line option, described once for both the help text and the typo check.
struct OptionSpec {
  std::string name;           ///< with its dash, e.g. "-truth_map"
  std::string value;          ///< placeholder of its value ("name", "file"); empty = switch
  std::string help;           ///< one line
  std::string default_value;  ///< shown as "(default: ...)" when not empty
};

/// PCL tool style: "Syntax is: <tool> <synopsis>", the description, then one line per
/// option with its default.
void printHelp(std::ostream& out, const std::string& tool, const std::string& synopsis,
               const std::string& description, const std::vector<OptionSpec>& options);

/// pcl::console silently ignores unknown options and a valued option given last without
/// its value; a mistyped option must not run with defaults instead. Fails with a one-line
/// `error` on either; otherwise returns the positional arguments in order.
bool checkArguments(int argc, const char* const* argv, const std::vector<OptionSpec>& options,
                    std::vector<std::string>& positional, std::string& error);

/// Writes "<tool>: error: <message>" as one line on stderr, control bytes of the message
/// escaped as \xNN; returns the exit status 1.
int fail(const std::string& tool, const std::string& message);

/// Read access to `-name value` options and switches, after checkArguments accepted them.
class Arguments {
 public:
  Arguments(int argc, char** argv) : argc_(argc), argv_(argv) {}
  /// `name` with its dash.
  std::optional<std::string> value(const std::string& name) const;
  bool has(const std::string& name) const;

 private:
  int argc_;
  char** argv_;
};

/// Concatenates option lists.
std::vector<OptionSpec> join(std::vector<OptionSpec> first, const std::vector<OptionSpec>& second);

/// -config plus one `-<key>` per GreenSegParameters field, with its value in `defaults`.
std::vector<OptionSpec> parameterOptions(const GreenSegParameters& defaults = GreenSegParameters());
/// -config F.yaml first, then each `-<key> value` on top, all checked by parseParameters.
bool parseParameterOptions(const Arguments& arguments, GreenSegParameters& parameters,
                           std::string& error);

/// -transform, -extrinsics, -extrinsics_file, -extrinsics_table.
std::vector<OptionSpec> extrinsicsOptions();
/// How a frame reaches base_link: one transform for every frame, a per-file table, or none
/// (the input is already in base_link).
struct ExtrinsicsSource {
  std::optional<Extrinsics> fixed;
  std::map<std::string, Extrinsics> table;
  bool use_table = false;
  /// The transform of the file at `path` (looked up by file name in a table).
  bool lookup(const std::string& path, std::optional<Extrinsics>& out, std::string& error) const;
};
bool parseExtrinsicsOptions(const Arguments& arguments, ExtrinsicsSource& source,
                            std::string& error);

/// A whole-number option from `min` to `max`; `out` keeps its value when the option is absent.
bool parseCount(const Arguments& arguments, const std::string& name, int min, int max, int& out,
                std::string& error);

/// -label_scheme greenseg|reference|groundfloor (default greenseg).
OptionSpec labelSchemeOption();
bool parseLabelScheme(const Arguments& arguments, LabelScheme& scheme, std::string& error);

/// -output_format binary_compressed|binary: the DATA kind of the PCD files a tool writes.
OptionSpec outputFormatOption();
/// `encoding` keeps its value when the option is absent.
bool parseOutputFormat(const Arguments& arguments, PCDEncoding& encoding, std::string& error);

/// A tool's command line, for parseCommandLine.
struct ToolSpec {
  std::string name;
  std::string synopsis;  ///< after the tool's name, e.g. "input.pcd output.pcd [options]"
  std::string description;
  std::vector<OptionSpec> options;
  std::size_t files = 2;  ///< how many positional file names the tool takes, or kAnyFiles
  /// Fewer command-line arguments than this print the help and exit 1.
  int min_arguments = 1;
};
/// ToolSpec::files of a tool that checks its positional arguments itself.
constexpr std::size_t kAnyFiles = static_cast<std::size_t>(-1);

/// -h (or no argument at all) prints the help and gives the exit status (0, or 1 without
/// arguments); a bad option or a wrong number of file names gives a one-line error and 1.
/// Returns std::nullopt, with the file names in `files`, when the tool should run.
std::optional<int> parseCommandLine(const ToolSpec& spec, int argc, char** argv,
                                    std::vector<std::string>& files);

/// A tool's main(): PCL's console silenced (errors are one line each), `run`, and any
/// exception turned into one error line.
int runTool(const std::string& tool, int argc, char** argv, int (*run)(int, char**));

/// -config plus the `-<key>` options of the named GreenSegParameters fields only, with their
/// defaults: each stage tool takes the parameters of its stage. parseParameterOptions reads
/// them.
std::vector<OptionSpec> stageParameterOptions(const std::vector<std::string>& keys);

}  // namespace pcl_greenseg::tools
