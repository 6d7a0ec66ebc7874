#include "pcl_greenseg/sim/greenhouse_builder.h"

#include <algorithm>
#include <cmath>

#include "pcl_greenseg/sim/greenhouse_layout.h"
#include "pcl_greenseg/sim/random.h"

namespace pcl_greenseg::sim {

Material GreenhouseLayout::material(double x, double y) const {
  const double ay = std::abs(y);
  if (!s.greenhouse || ay <= corridorEdge() || x < xMin() || x > xMax()) return s.floor_material;
  const bool north = y > 0.0;
  if (ay > rowEnd(north)) return s.floor_material;
  const int k = static_cast<int>(std::floor(x / pitch() + 0.5));  // nearest row
  if (ay >= rowStart() && std::abs(x - rowX(k)) <= 0.5 * s.row_width) return Material::kSoil;
  const int aisle =
      std::clamp(static_cast<int>(std::floor(x / pitch())), 0, std::max(0, s.aisles_per_side - 1));
  const std::size_t n = s.aisle_materials.size();
  return n == 0 ? s.floor_material : s.aisle_materials[(aisle + (north ? 0 : 1)) % n];
}

namespace {

struct Builder {
  const SceneDescription& s;
  const GreenhouseLayout layout;
  const Terrain& terrain;
  Random rng;
  std::vector<Primitive> out;

  double base(double x, double y) const { return terrain.baseHeight(x, y); }
  Eigen::Vector3d at(double x, double y, double z_above) const {
    return Eigen::Vector3d(x, y, base(x, y) + z_above);
  }

  void plants(int k, bool north) {
    const double sign = north ? 1.0 : -1.0;
    const double x = layout.rowX(k);
    const double half = 0.5 * s.row_width;
    for (double d = layout.rowStart() + 0.5 * s.plant_spacing; d < layout.rowEnd(north);
         d += s.plant_spacing) {
      const double px = x + rng.uniform(-0.05, 0.05);
      const double py = sign * (d + rng.uniform(-0.1, 0.1) * s.plant_spacing);
      const double top = s.plant_height * rng.uniform(0.9, 1.0);
      out.push_back(Primitive::capsule(ElementClass::kStem, at(px, py, -0.05), at(px, py, top),
                                       s.stem_radius));
      const int clusters = std::max(1, static_cast<int>(std::ceil((top - s.foliage_bottom) / 0.2)));
      for (int c = 0; c < clusters; ++c) {
        const Eigen::Vector3d axes(rng.uniform(0.12, 0.25), rng.uniform(0.12, 0.22),
                                   rng.uniform(0.08, 0.16));
        const double reach = std::max(0.0, half + s.leaf_overhang - axes.x());
        const double cx = x + rng.uniform(-reach, reach);
        const double cy = py + rng.uniform(-0.15, 0.15);
        const double cz =
            std::clamp(rng.uniform(s.foliage_bottom, top), s.foliage_bottom + axes.z(),
                       std::max(s.foliage_bottom + axes.z(), top - axes.z()));
        out.push_back(
            Primitive::ellipsoid(ElementClass::kFoliage, at(cx, cy, cz), axes, s.foliage_porosity));
      }
    }
    for (double side : {-0.2, 0.2}) {  // hoses lie on the (sloped) floor along the plant line
      out.push_back(Primitive::capsule(
          ElementClass::kHose, at(x + side, sign * layout.rowStart(), s.hose_radius),
          at(x + side, sign * layout.rowEnd(north), s.hose_radius), s.hose_radius));
    }
    for (double d = layout.rowStart(); d <= layout.rowEnd(north) + 1e-9; d += s.post_spacing)
      out.push_back(Primitive::capsule(ElementClass::kPost, at(x, sign * d, -0.1),
                                       at(x, sign * d, s.post_height), s.post_radius));
    out.push_back(Primitive::capsule(ElementClass::kCable,
                                     at(x, sign * layout.rowStart(), s.cable_height),
                                     at(x, sign * layout.rowEnd(north), s.cable_height), 0.004));
    for (double offset : {0.35, 0.55}) {  // heating pipe pair across the row head
      const double y = sign * (layout.corridorEdge() + offset * s.headland);
      out.push_back(Primitive::capsule(ElementClass::kHeatingPipe, at(x - half, y, s.pipe_height),
                                       at(x + half, y, s.pipe_height), s.pipe_radius));
    }
  }

  void residue(int k, bool north) {
    const double sign = north ? 1.0 : -1.0;
    const double x0 = layout.rowX(k) + 0.5 * s.row_width,
                 x1 = layout.rowX(k + 1) - 0.5 * s.row_width;
    const double length = layout.rowEnd(north) - layout.rowStart();
    const int items = rng.poisson(s.residue_density * (x1 - x0) * length);
    for (int n = 0; n < items; ++n) {
      const double x = rng.uniform(x0, x1),
                   y = sign * (layout.rowStart() + rng.uniform(0.0, length));
      const Eigen::Vector3d axes(rng.uniform(0.04, 0.12), rng.uniform(0.04, 0.12),
                                 rng.uniform(0.01, 0.025));
      out.push_back(Primitive::ellipsoid(ElementClass::kResidue, at(x, y, 0.5 * axes.z()), axes));
    }
  }

  void roof(double y_min, double y_max) {
    for (double x = layout.xMin(); x <= layout.xMax() + 1e-9; x += s.arc_spacing) {
      for (double y0 = y_min; y0 < y_max - 1e-9; y0 += 8.0) {
        const double span = std::min(8.0, y_max - y0);
        Eigen::Vector3d previous;
        for (int piece = 0; piece <= 8; ++piece) {
          const double u = piece / 8.0;
          const double z = s.arc_eave + (s.arc_ridge - s.arc_eave) * 4.0 * u * (1.0 - u);
          const Eigen::Vector3d p = at(x, y0 + u * span, z);
          if (piece > 0)
            out.push_back(Primitive::capsule(ElementClass::kRoofArc, previous, p, 0.025));
          previous = p;
        }
      }
    }
  }
};

}  // namespace

World buildWorld(const SceneDescription& scene) {
  const GreenhouseLayout layout(scene);
  double x0 = -10.0, x1 = 30.0, y0 = -15.0, y1 = 15.0;
  if (scene.greenhouse) {
    x0 = layout.xMin() - 4.0;
    x1 = layout.xMax() + 4.0;
    y0 = -layout.rowEnd(false) - 4.0;
    y1 = layout.rowEnd(true) + 4.0;
  }
  for (const auto& b : scene.extra_boxes) {
    x0 = std::min(x0, b[0] - 1.0);
    x1 = std::max(x1, b[3] + 1.0);
    y0 = std::min(y0, b[1] - 1.0);
    y1 = std::max(y1, b[4] + 1.0);
  }
  auto terrain = std::make_shared<const Terrain>(
      scene, [layout](double x, double y) { return layout.material(x, y); }, x0, x1, y0, y1);
  Builder builder{scene, layout, *terrain, Random(Random::mix(scene.layout_seed)), {}};
  if (scene.greenhouse) {
    for (bool north : {true, false}) {
      for (int k = 0; k <= scene.aisles_per_side; ++k) builder.plants(k, north);
      for (int k = 0; k < scene.aisles_per_side; ++k) builder.residue(k, north);
    }
    builder.roof(-layout.rowEnd(false), layout.rowEnd(true));
  }
  for (const auto& b : scene.extra_boxes) {
    const double base = terrain->baseHeight(0.5 * (b[0] + b[3]), 0.5 * (b[1] + b[4]));
    builder.out.push_back(Primitive::box(ElementClass::kBox,
                                         Eigen::Vector3d(b[0], b[1], base + b[2]),
                                         Eigen::Vector3d(b[3], b[4], base + b[5])));
  }
  World world(terrain, std::move(builder.out), scene.robot_height);
  world.setTruthRules(scene.elements);
  return world;
}

}  // namespace pcl_greenseg::sim
