#pragma once

#include <ostream>
#include <string>
#include <vector>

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

/// Writes "<tool>: error: <message>" as one line on stderr; returns the exit status 1.
int fail(const std::string& tool, const std::string& message);

}  // namespace pcl_greenseg::tools
