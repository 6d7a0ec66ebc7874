#pragma once

#include <memory>

#include "pcl_greenseg/sim/scene_description.h"
#include "pcl_greenseg/sim/world.h"

namespace pcl_greenseg::sim {

/// Builds the world of a scene, deterministically from scene.layout_seed:
/// - terrain: the sloped plane, zones of GreenhouseLayout, per-material roughness;
/// - per plant (every plant_spacing along each row, jittered): a stem capsule and leaf-cluster
///   ellipsoids from foliage_bottom to plant_height, porous, reaching leaf_overhang over the
///   aisle edge (so a cluster at 0.8 m over the aisle is "above", a stem at 0.3 m "obstacle");
/// - two irrigation hoses per row, 0.2 m either side of the plant line, lying on the floor;
/// - steel posts every post_spacing along each row line and at every row head;
/// - a pair of heating pipes along each row head, in the headland, leaving the aisles open;
/// - roof arcs (capsule polylines, eave to ridge, spans of 8 m in y) and a cable over every row;
/// - harvest residue: flat ellipsoids on the aisle floors;
/// - extra_boxes (with greenhouse: false, only these and the floor).
World buildWorld(const SceneDescription& scene);

}  // namespace pcl_greenseg::sim
