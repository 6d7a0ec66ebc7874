#include "pcl_greenseg/sim/scene_io.h"

#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <variant>

#include "pcl_greenseg/io/parameters_io.h"
#include "pcl_greenseg/io/pcd_io.h"

namespace pcl_greenseg::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Range {
  double lo = -kInf, hi = kInf;
};

using Target = std::variant<double*, int*, bool*, std::uint64_t*, Material*, TruthRule*,
                            std::vector<Material>*, std::vector<std::array<double, 6>>*,
                            std::array<double, 6>*>;

struct Field {
  Field(std::string n, Target t, std::string c, Range r = {}, std::string s = "")
      : name(std::move(n)), target(t), comment(std::move(c)), range(r), section(std::move(s)) {}
  std::string name;
  Target target;
  std::string comment;
  Range range;
  std::string section;
};

const char* const kMaterialNames[kNumMaterials] = {"concrete", "sand", "gravel", "soil"};
const char* const kElementNames[kNumElementClasses] = {
    "post", "stem", "foliage", "hose", "residue", "heating_pipe", "roof_arc", "cable", "box"};

/// One table for parser and writer: built over the description it reads into or writes.
std::vector<Field> fields(SceneDescription& s) {
  const Range positive{1e-6, kInf}, non_negative{0.0, kInf}, share{0.0, 1.0};
  std::vector<Field> f = {
      {"greenhouse",
       &s.greenhouse,
       "build the greenhouse; false: floor and extra_boxes only",
       {},
       "layout (paper Sec. 3.1.1)"},
      {"layout_seed", &s.layout_seed, "seed of the geometry (plants, residue, roughness)"},
      {"corridor_width", &s.corridor_width, "[m] central concrete corridor", positive},
      {"aisle_width", &s.aisle_width, "[m] free floor between two crop rows", positive},
      {"row_width", &s.row_width, "[m] foliage band of a row", positive},
      {"aisles_per_side", &s.aisles_per_side, "lateral aisles on each side", {0, 100}},
      {"north_length", &s.north_length, "[m] aisle length north (+y)", non_negative},
      {"south_length", &s.south_length, "[m] aisle length south (-y)", non_negative},
      {"headland", &s.headland, "[m] corridor edge to first plant", non_negative},
      {"plant_height", &s.plant_height, "[m] tomato plants", positive},
      {"plant_spacing", &s.plant_spacing, "[m] along a row", {0.05, kInf}},
      {"foliage_bottom", &s.foliage_bottom, "[m] lowest leaf clusters", non_negative},
      {"foliage_porosity", &s.foliage_porosity, "share of rays passing a leaf cluster", share},
      {"leaf_overhang", &s.leaf_overhang, "[m] leaves over the aisle edge", non_negative},
      {"stem_radius", &s.stem_radius, "[m]", positive},
      {"post_spacing", &s.post_spacing, "[m] steel posts along rows and row heads", {0.5, kInf}},
      {"post_radius", &s.post_radius, "[m]", positive},
      {"post_height", &s.post_height, "[m]", positive},
      {"arc_spacing", &s.arc_spacing, "[m] roof arcs along the corridor", {0.5, kInf}},
      {"arc_eave", &s.arc_eave, "[m] roof arc height at its ends", positive},
      {"arc_ridge", &s.arc_ridge, "[m] roof arc height at its top", positive},
      {"cable_height", &s.cable_height, "[m] crop-support cables above the rows", positive},
      {"hose_radius", &s.hose_radius, "[m] irrigation hoses along the rows", positive},
      {"pipe_radius", &s.pipe_radius, "[m] heating pipes at the row heads", positive},
      {"pipe_height", &s.pipe_height, "[m] heating pipe axis above the floor", non_negative},
      {"residue_density",
       &s.residue_density,
       "harvest residue items per m^2 of aisle",
       {0.0, 10.0}},
      {"slope_x", &s.slope_x, "dz/dx along the corridor", {-0.2, 0.2}, "terrain"},
      {"slope_y", &s.slope_y, "dz/dy (1 % northern gradient)", {-0.2, 0.2}},
      {"terrain_cell", &s.terrain_cell, "[m] height-field resolution", {0.005, 1.0}},
      {"floor_material", &s.floor_material, "corridor and everything outside the rows"},
      {"aisle_materials", &s.aisle_materials, "materials of the aisles, cycled"},
  };
  for (int m = 0; m < kNumMaterials; ++m) {
    const std::string n = kMaterialNames[m];
    MaterialModel& model = s.materials[m];
    f.push_back({n + "_roughness",
                 &model.roughness,
                 "[m] peak height noise",
                 {0.0, 0.2},
                 m == 0 ? "materials" : ""});
    f.push_back({n + "_wavelength", &model.wavelength, "[m] height noise lattice", {0.005, 10}});
    f.push_back({n + "_offset", &model.offset, "[m] level against the base plane", {-0.2, 0.2}});
    f.emplace_back(n + "_dropout", &model.dropout, "share of invalid pixels", share);
  }
  for (int e = 0; e < kNumElementClasses; ++e) {
    const std::string n = kElementNames[e];
    ElementModel& model = s.elements[e];
    f.push_back({n + "_truth",
                 &model.truth,
                 "ground | obstacle | auto (by height)",
                 {},
                 e == 0 ? "element classes" : ""});
    f.emplace_back(n + "_dropout", &model.dropout, "share of invalid pixels", share);
  }
  const std::vector<Field> rest = {
      {"extra_boxes", &s.extra_boxes, "x0 y0 z0 x1 y1 z1 per box (z above the base plane)"},
      {"robot_height", &s.robot_height, "[m] H_robot: obstacle / above boundary", positive},
      {"mount",
       &s.mount,
       "camera in base_link: x y z [m] roll pitch yaw [deg]",
       {},
       "sensor (D435)"},
      {"min_range", &s.min_range, "[m] nearest valid depth", positive},
      {"max_range", &s.max_range, "[m] farthest valid depth", positive},
      {"depth_noise", &s.depth_noise, "sigma(z) = z^2 subpixel / (f baseline)"},
      {"subpixel", &s.subpixel, "[px] stereo subpixel error", non_negative},
      {"baseline", &s.baseline, "[m] stereo baseline", positive},
      {"stereo_shadow", &s.stereo_shadow, "invalid band left of foreground edges"},
      {"edge_jump", &s.edge_jump, "relative depth jump of an edge pixel", positive},
      {"edge_dropout", &s.edge_dropout, "share of edge pixels lost", share},
      {"artefacts", &s.artefacts, "ghosts, glare and flying pixels", {}, "artefacts"},
      {"flying_rate", &s.flying_rate, "share of edge pixels flying at full backlight", share},
      {"ghost_patches", &s.ghost_patches, "multipath patches per frame at sin(el) = 1", {0, 100}},
      {"ghost_density", &s.ghost_density, "share of floor pixels of a patch", share},
      {"ghost_depth_min", &s.ghost_depth_min, "[m] ghosts below the floor, least", {0.01, 5}},
      {"ghost_depth_max", &s.ghost_depth_max, "[m] ghosts below the floor, most", {0.01, 5}},
      {"saturation_patches",
       &s.saturation_patches,
       "blind spots per frame at sin(el) = 1",
       {0, 100}},
      {"flare_patches",
       &s.flare_patches,
       "flare patches per frame at cos(el) = 1, facing sun",
       {0, 100}},
      {"flare_lost", &s.flare_lost, "share of flare pixels lost", share},
      {"flare_corrupt", &s.flare_corrupt, "share of flare pixels with a wrong depth", share},
      {"roll_amplitude", &s.roll_amplitude, "[deg] wheel-level roll noise", {0, 10}, "motion"},
      {"pitch_amplitude", &s.pitch_amplitude, "[deg] wheel-level pitch noise", {0, 10}},
      {"corridor_speed", &s.corridor_speed, "[m/s] along the central corridor", positive},
      {"row_speed", &s.row_speed, "[m/s] between the rows", positive},
      {"turn_rate", &s.turn_rate, "[deg/s] rotation in place", positive},
  };
  f.insert(f.end(), rest.begin(), rest.end());
  return f;
}

std::string rangeText(const Range& r) {
  return "[" + formatNumber(r.lo) + ", " + (std::isinf(r.hi) ? "inf" : formatNumber(r.hi)) + "]";
}

bool single(const YamlEntry& e, std::string& error) {
  if (e.values.size() != 1 || e.sequence) {
    error = e.where() + ": expected one value";
    return false;
  }
  return true;
}

struct Reader {
  const YamlEntry& e;
  const Field& field;
  std::string& error;

  bool checkRange(double v) const {
    if (v < field.range.lo || v > field.range.hi) {
      error = e.where() + ": " + formatNumber(v) + " is outside " + rangeText(field.range);
      return false;
    }
    return true;
  }
  bool operator()(double* out) const {
    std::vector<double> v;
    if (!yamlNumbers(e, 0, v, error) || !checkRange(v[0])) return false;
    *out = v[0];
    return true;
  }
  bool operator()(int* out) const {
    std::vector<double> v;
    if (!yamlNumbers(e, 0, v, error)) return false;
    if (v[0] != std::floor(v[0])) {
      error = e.where() + ": expected an integer";
      return false;
    }
    if (!checkRange(v[0])) return false;
    *out = static_cast<int>(v[0]);
    return true;
  }
  bool operator()(std::uint64_t* out) const {
    std::vector<double> v;
    if (!yamlNumbers(e, 0, v, error)) return false;
    if (v[0] != std::floor(v[0]) || v[0] < 0 || v[0] > 9007199254740992.0) {
      error = e.where() + ": expected a non-negative integer";
      return false;
    }
    *out = static_cast<std::uint64_t>(v[0]);
    return true;
  }
  bool operator()(bool* out) const {
    if (!single(e, error)) return false;
    const std::string& t = e.values[0];
    if (t == "true")
      *out = true;
    else if (t == "false")
      *out = false;
    else {
      error = e.where() + ": expected true or false, got '" + printable(t) + "'";
      return false;
    }
    return true;
  }
  bool material(const std::string& t, Material& out) const {
    if (fromString(t, out)) return true;
    error =
        e.where() + ": unknown material '" + printable(t) + "' (concrete | sand | gravel | soil)";
    return false;
  }
  bool operator()(Material* out) const { return single(e, error) && material(e.values[0], *out); }
  bool operator()(TruthRule* out) const {
    if (!single(e, error)) return false;
    if (fromString(e.values[0], *out)) return true;
    error = e.where() + ": expected ground, obstacle or auto, got '" + printable(e.values[0]) + "'";
    return false;
  }
  bool operator()(std::vector<Material>* out) const {
    std::vector<Material> list;
    for (const std::string& t : e.values) {
      Material m;
      if (!material(t, m)) return false;
      list.push_back(m);
    }
    if (list.empty()) {
      error = e.where() + ": expected a list of at least one material";
      return false;
    }
    *out = list;
    return true;
  }
  bool operator()(std::vector<std::array<double, 6>>* out) const {
    std::vector<double> v;
    if (!e.values.empty() && !yamlNumbers(e, e.values.size(), v, error)) return false;
    if (v.size() % 6 != 0) {
      error = e.where() + ": expected 6 numbers per box, got " + std::to_string(v.size());
      return false;
    }
    out->clear();
    for (std::size_t i = 0; i < v.size(); i += 6) {
      std::array<double, 6> box;
      for (int k = 0; k < 6; ++k) box[k] = v[i + k];
      if (box[0] >= box[3] || box[1] >= box[4] || box[2] >= box[5]) {
        error = e.where() + ": box " + std::to_string(i / 6) + " has min >= max";
        return false;
      }
      out->push_back(box);
    }
    return true;
  }
  bool operator()(std::array<double, 6>* out) const {
    std::vector<double> v;
    if (!yamlNumbers(e, 6, v, error)) return false;
    for (int k = 0; k < 6; ++k) (*out)[k] = v[k];
    return true;
  }
};

struct Writer {
  std::string operator()(const double* v) const { return formatNumber(*v); }
  std::string operator()(const int* v) const { return std::to_string(*v); }
  std::string operator()(const std::uint64_t* v) const { return std::to_string(*v); }
  std::string operator()(const bool* v) const { return *v ? "true" : "false"; }
  std::string operator()(const Material* v) const { return toString(*v); }
  std::string operator()(const TruthRule* v) const { return toString(*v); }
  std::string operator()(const std::vector<Material>* v) const {
    std::string t = "[";
    for (std::size_t i = 0; i < v->size(); ++i) t += (i ? ", " : "") + toString((*v)[i]);
    return t + "]";
  }
  std::string operator()(const std::vector<std::array<double, 6>>* v) const {
    std::string t = "[";
    for (std::size_t i = 0; i < v->size(); ++i)
      for (int k = 0; k < 6; ++k) t += (i || k ? ", " : "") + formatNumber((*v)[i][k]);
    return t + "]";
  }
  std::string operator()(const std::array<double, 6>* v) const {
    std::string t = "[";
    for (int k = 0; k < 6; ++k) t += (k ? ", " : "") + formatNumber((*v)[k]);
    return t + "]";
  }
};

}  // namespace

std::string toString(Material material) { return kMaterialNames[static_cast<int>(material)]; }
std::string toString(TruthRule rule) {
  return rule == TruthRule::kGround ? "ground" : rule == TruthRule::kObstacle ? "obstacle" : "auto";
}
std::string toString(ElementClass element) { return kElementNames[static_cast<int>(element)]; }
bool fromString(const std::string& text, Material& out) {
  for (int m = 0; m < kNumMaterials; ++m)
    if (text == kMaterialNames[m]) {
      out = static_cast<Material>(m);
      return true;
    }
  return false;
}
bool fromString(const std::string& text, TruthRule& out) {
  if (text == "ground")
    out = TruthRule::kGround;
  else if (text == "obstacle")
    out = TruthRule::kObstacle;
  else if (text == "auto")
    out = TruthRule::kAuto;
  else
    return false;
  return true;
}

bool parseScene(const std::string& yaml, SceneDescription& scene, std::string& error) {
  std::vector<YamlEntry> entries;
  if (!parseFlatYaml(yaml, entries, error)) return false;
  SceneDescription result = scene;
  const std::vector<Field> table = fields(result);
  for (const YamlEntry& entry : entries) {
    const Field* field = nullptr;
    for (const Field& f : table)
      if (f.name == entry.key) field = &f;
    if (!field) {
      error = entry.where() + ": unknown scene key";
      return false;
    }
    if (!std::visit(Reader{entry, *field, error}, field->target)) return false;
  }
  if (result.min_range >= result.max_range) {
    error = "'min_range' must be below 'max_range'";
    return false;
  }
  if (result.ghost_depth_min > result.ghost_depth_max) {
    error = "'ghost_depth_min' must not exceed 'ghost_depth_max'";
    return false;
  }
  if (result.arc_ridge < result.arc_eave) {
    error = "'arc_ridge' must not be below 'arc_eave'";
    return false;
  }
  scene = result;
  return true;
}

bool loadScene(const std::string& path, SceneDescription& scene, std::string& error) {
  std::string text;
  if (!readTextFile(path, text, error)) return false;
  if (!parseScene(text, scene, error)) {
    error = path + ": " + error;
    return false;
  }
  return true;
}

std::string toYaml(const SceneDescription& scene) {
  SceneDescription copy = scene;
  std::string text =
      "# pcl_greenseg_simulate scene (docs/simulator.md). Lengths in metres, angles in degrees.\n";
  for (const Field& f : fields(copy)) {
    if (!f.section.empty()) text += "\n# ---- " + f.section + "\n";
    text += f.name + ": " + std::visit(Writer{}, f.target);
    text += "  # " + f.comment + "\n";
  }
  return text;
}

bool saveScene(const std::string& path, const SceneDescription& scene, std::string& error) {
  return writeTextFileAtomic(path, toYaml(scene), error);
}

}  // namespace pcl_greenseg::sim
