// Extrinsics text (src/io/extrinsics.cpp): the command-line forms (12 numbers, x,y,z,r,p,y),
// the YAML file and the per-frame table. Every accepted transform must be a rotation.

#include "fuzz_common.h"
#include "pcl_greenseg/io/extrinsics.h"

namespace {

void requireRotation(const pcl_greenseg::Extrinsics& extrinsics) {
  if (!pcl_greenseg::validateRotation(extrinsics.linear()).empty() ||
      !extrinsics.translation().allFinite())
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string error;
  pcl_greenseg::Extrinsics extrinsics;
  if (pcl_greenseg::parseTransform(text, extrinsics, error)) requireRotation(extrinsics);
  if (pcl_greenseg::parseXyzRpy(text, extrinsics, error)) requireRotation(extrinsics);
  const std::string path = greenseg_fuzz::inputFile().write(data, size);
  if (pcl_greenseg::loadExtrinsicsFile(path, extrinsics, error)) requireRotation(extrinsics);
  std::map<std::string, pcl_greenseg::Extrinsics> table;
  if (pcl_greenseg::loadExtrinsicsTable(path, table, error))
    for (const auto& entry : table) requireRotation(entry.second);
  return 0;
}
