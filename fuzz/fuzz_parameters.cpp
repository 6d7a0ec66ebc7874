// The YAML parameter file (src/io/parameters_io.cpp). Every accepted set must validate() and
// survive toYaml -> parseParameters unchanged in its text.

#include "fuzz_common.h"
#include "pcl_greenseg/io/parameters_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string error;
  pcl_greenseg::GreenSegParameters parameters;
  if (!pcl_greenseg::parseParameters(text, parameters, error)) return 0;
  if (!pcl_greenseg::validate(parameters).empty()) std::abort();
  const std::string yaml = pcl_greenseg::toYaml(parameters);
  pcl_greenseg::GreenSegParameters again;
  if (!pcl_greenseg::parseParameters(yaml, again, error) || pcl_greenseg::toYaml(again) != yaml)
    std::abort();
  return 0;
}
