#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pcl_greenseg::sim {

/// Floor surfaces of the greenhouse (paper Sec. 3.1.1: concrete corridor, sand, gravel and
/// tilled soil in the aisles).
enum class Material { kConcrete, kSand, kGravel, kSoil };
constexpr int kNumMaterials = 4;

/// How the truth labels a solid element: always ground, always obstacle, or by its height
/// above the local terrain against robot_height (obstacle <= H_robot < above).
enum class TruthRule { kGround, kObstacle, kAuto };

/// Classes of solid elements; each has its truth rule and its dropout in the scene file.
enum class ElementClass {
  kPost,         ///< steel posts of the structure
  kStem,         ///< tomato stems
  kFoliage,      ///< porous leaf clusters
  kHose,         ///< irrigation hoses on the floor along the rows
  kResidue,      ///< harvest residue (leaves, fruit) on the aisle floor
  kHeatingPipe,  ///< heating pipes along the row heads, next to the corridor
  kRoofArc,      ///< roof arcs
  kCable,        ///< crop-support cables above the rows
  kBox,          ///< user boxes (extra_boxes)
};
constexpr int kNumElementClasses = 9;

/// Surface model of a floor material: value-noise roughness and a level offset (abrupt
/// steps between zones); dropout is the share of pixels a dark or specular surface loses.
struct MaterialModel {
  double roughness = 0.0;   ///< [m] peak amplitude of the height noise
  double wavelength = 0.2;  ///< [m] lattice spacing of the height noise
  double offset = 0.0;      ///< [m] level relative to the sloped base plane
  double dropout = 0.0;     ///< [0, 1] share of invalid pixels
};

struct ElementModel {
  TruthRule truth = TruthRule::kAuto;
  double dropout = 0.0;  ///< [0, 1] share of invalid pixels (black hoses, specular steel)
};

/// Everything that defines a simulated world and sensor; the scene YAML has one key per field
/// (scene_io.h). Lengths in metres, angles in degrees. Defaults: the AgroConnect greenhouse of
/// the paper (Sec. 3.1.1) and the robot setup of Sec. 3.2 / 5.1.
struct SceneDescription {
  // ---- layout -------------------------------------------------------------------------------
  bool greenhouse = true;         ///< false: terrain (floor_material) and extra_boxes only
  std::uint64_t layout_seed = 1;  ///< the world's geometry; -seed only drives noise and motion
  double corridor_width = 2.0;    ///< central concrete corridor
  double aisle_width = 1.0;       ///< free floor between two crop rows
  double row_width = 1.0;         ///< foliage band of a row: pitch = aisle_width + row_width
  int aisles_per_side = 11;
  double north_length = 12.5;  ///< aisle lengths north (+y) and south (-y) of the corridor
  double south_length = 22.5;
  double headland = 0.6;  ///< floor between the corridor edge and the first plant
  double plant_height = 2.0;
  double plant_spacing = 0.5;
  double foliage_bottom = 0.3;  ///< lowest leaf clusters
  double foliage_porosity = 0.35;
  double leaf_overhang = 0.15;  ///< leaves reaching over the aisle edge
  double stem_radius = 0.012;
  double post_spacing = 4.0;  ///< along every row, and at every row head
  double post_radius = 0.04;
  double post_height = 3.5;
  double arc_spacing = 4.0;  ///< roof arcs across the corridor direction
  double arc_eave = 3.5;
  double arc_ridge = 4.5;
  double cable_height = 2.4;
  double hose_radius = 0.0125;
  double pipe_radius = 0.025;
  double pipe_height = 0.15;      ///< axis height of the heating pipes
  double residue_density = 0.15;  ///< items per m^2 of aisle floor

  // ---- terrain ------------------------------------------------------------------------------
  double slope_x = 0.005;  ///< dz/dx along the corridor
  double slope_y = 0.01;   ///< dz/dy: the paper's 1 % northern gradient
  double terrain_cell = 0.02;
  Material floor_material = Material::kConcrete;  ///< greenhouse: false, and outside the rows
  std::vector<Material> aisle_materials = {Material::kSand, Material::kGravel, Material::kSoil};
  std::array<MaterialModel, kNumMaterials> materials = {{
      {0.001, 0.5, 0.0, 0.0},     // concrete: smooth
      {0.006, 0.25, -0.01, 0.0},  // compacted sand, 1 cm below the corridor
      {0.012, 0.04, 0.0, 0.02},   // gravel: centimetre-scale roughness
      {0.03, 0.35, -0.02, 0.05},  // tilled soil: ridges, dark
  }};
  std::array<ElementModel, kNumElementClasses> elements = {{
      {TruthRule::kAuto, 0.15},     // post: galvanised steel, specular
      {TruthRule::kAuto, 0.0},      // stem
      {TruthRule::kAuto, 0.02},     // foliage
      {TruthRule::kObstacle, 0.4},  // hose: black polyethylene
      {TruthRule::kGround, 0.1},    // residue: flat litter
      {TruthRule::kAuto, 0.25},     // heating pipe: specular steel
      {TruthRule::kAuto, 0.0},      // roof arc
      {TruthRule::kAuto, 0.0},      // cable
      {TruthRule::kAuto, 0.0},      // user box
  }};
  /// x0 y0 z0 x1 y1 z1 of axis-aligned boxes, z relative to the base plane under their centre.
  std::vector<std::array<double, 6>> extra_boxes;
  double robot_height = 0.5;  ///< H_robot: obstacle / above boundary of the truth

  // ---- sensor (D435) ------------------------------------------------------------------------
  std::array<double, 6> mount = {0.4, 0.0, 0.5, 0.0, 30.0, 0.0};  ///< x y z roll pitch yaw
  double min_range = 0.2;
  double max_range = 10.0;
  bool depth_noise = true;
  double subpixel = 0.08;     ///< [px] stereo matching error
  double baseline = 0.05;     ///< [m]
  bool stereo_shadow = true;  ///< invalid band left of foreground edges
  double edge_jump = 0.05;    ///< relative depth jump that makes an edge pixel
  double edge_dropout = 0.3;  ///< share of edge pixels lost

  // ---- artefacts (scaled by the solar scenario, solar_scenario.h) ---------------------------
  bool artefacts = true;
  double flying_rate = 0.5;       ///< share of foreground edge pixels that fly, at full backlight
  double ghost_patches = 3.0;     ///< mean multipath patches per frame, at sin(elevation) = 1
  double ghost_density = 0.5;     ///< share of floor pixels of a patch that are ghosts
  double ghost_depth_min = 0.05;  ///< [m] how far below the floor ghosts appear
  double ghost_depth_max = 0.5;
  double saturation_patches = 2.0;  ///< blind spots of the cover, at sin(elevation) = 1
  double flare_patches = 3.0;       ///< lens flare patches, at cos(elevation) = 1 facing the sun
  double flare_lost = 0.6;          ///< share of flare pixels without depth
  double flare_corrupt = 0.3;       ///< share of flare pixels with a wrong depth

  // ---- motion -------------------------------------------------------------------------------
  double roll_amplitude = 0.8;  ///< [deg] wheel-level tilt noise (peak)
  double pitch_amplitude = 0.8;
  double corridor_speed = 1.0;  ///< [m/s]
  double row_speed = 0.5;
  double turn_rate = 30.0;  ///< [deg/s] rotation in place
};

std::string toString(Material material);
std::string toString(TruthRule rule);
std::string toString(ElementClass element);
bool fromString(const std::string& text, Material& out);
bool fromString(const std::string& text, TruthRule& out);

}  // namespace pcl_greenseg::sim
