#include "tool_common.h"

#include <algorithm>
#include <iostream>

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

}  // namespace pcl_greenseg::tools
