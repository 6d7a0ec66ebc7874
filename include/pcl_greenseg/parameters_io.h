#pragma once

#include <string>

#include "pcl_greenseg/parameters.h"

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

}  // namespace pcl_greenseg
