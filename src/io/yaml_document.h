#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

namespace pcl_greenseg {
namespace detail {

/// The one YAML document of `text` (a null node when there is none), for every YAML reader
/// of the library instead of YAML::LoadAll: yaml-cpp 0.7's LoadAll never returns on a ','
/// outside [] or {} (it yields the same empty document forever and allocates until memory
/// runs out; found by fuzz/fuzz_parameters). False with a one-line `error` on a second
/// document or such a token; yaml-cpp's syntax errors are thrown as YAML::Exception.
bool loadYamlDocument(const std::string& text, YAML::Node& root, std::string& error);

}  // namespace detail
}  // namespace pcl_greenseg
