#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "pcl_greenseg/common/parameters.h"

namespace pcl_greenseg {

/// Reads a YAML mapping whose keys are exactly the GreenSegParameters field names (any
/// subset; missing keys keep the value already in `parameters`). Unknown keys, wrong types
/// and values that fail validate() are errors: returns false with one line in `error`
/// naming the file, the key and (where yaml-cpp knows it) the line.
bool loadParameters(const std::string& path, GreenSegParameters& parameters, std::string& error);

/// Same, from YAML text (used by loadParameters and tests).
bool parseParameters(const std::string& yaml, GreenSegParameters& parameters, std::string& error);

/// Every parameter as YAML, with a comment per key (Table 2 name and unit).
std::string toYaml(const GreenSegParameters& parameters);

// ---- helpers shared by the library's text formats (parameters, extrinsics, PCD headers) --

/// A value from an arbitrary file, made safe to echo in a one-line message: control
/// characters become '?', and it is cut at 40 characters ("...").
std::string printable(const std::string& text);

/// Strict, locale-independent number parse of the whole of `text` ("0.5", "-2e-3", "+1");
/// "1.5abc", "1,5", "", "nan" and "inf" are rejected: every text format of the library needs
/// finite numbers, and a typo must never read as a truncated value.
bool parseNumber(const std::string& text, double& out);

/// The shortest text that parseNumber reads back as exactly `value` ("0.12", "30.0").
std::string formatNumber(double value);

/// One key of a flat YAML mapping, the shape of every YAML file this library reads.
struct YamlEntry {
  std::string key;
  int line = 0;                     ///< 1-based line of the key
  std::vector<std::string> values;  ///< the scalar, or the items of a sequence; empty = null
  bool sequence = false;
  bool quoted = false;  ///< some value was written in quotes: a string, never a number

  /// "'key' (line N)", how error messages name the entry.
  std::string where() const;
};

/// Parses `yaml` (YAML or JSON) as a mapping whose values are scalars or sequences of
/// scalars, in file order. An empty document (or only comments) is an empty mapping. Syntax
/// errors, non-mapping documents, repeated keys and nested mappings give one line in `error`.
bool parseFlatYaml(const std::string& yaml, std::vector<YamlEntry>& entries, std::string& error);

/// The entry's values as numbers (parseNumber); `count` of them, or a single scalar when
/// `count` is 0. Quoted strings, nulls and a wrong count are errors naming the entry.
bool yamlNumbers(const YamlEntry& entry, std::size_t count, std::vector<double>& out,
                 std::string& error);

}  // namespace pcl_greenseg
