#pragma once

#include <string>

#include "pcl_greenseg/sim/scene_description.h"

namespace pcl_greenseg::sim {

/// The scene file: a flat YAML mapping with one key per SceneDescription field (any subset;
/// missing keys keep their value). Materials and element classes are prefixed keys
/// (`gravel_roughness`, `hose_truth`, `post_dropout`); `mount` is [x, y, z, roll, pitch, yaw];
/// `aisle_materials` a list of material names; `extra_boxes` a flat list of 6 numbers per box.
/// Unknown keys, wrong types and out-of-range values give false and one line in `error`
/// naming the key and its line.
bool parseScene(const std::string& yaml, SceneDescription& scene, std::string& error);
bool loadScene(const std::string& path, SceneDescription& scene, std::string& error);

/// Every key with a comment; parseScene reads it back to an identical description.
std::string toYaml(const SceneDescription& scene);
/// toYaml through a temporary file and rename.
bool saveScene(const std::string& path, const SceneDescription& scene, std::string& error);

}  // namespace pcl_greenseg::sim
