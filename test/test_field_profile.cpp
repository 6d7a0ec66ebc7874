// The field profile (issue 19) on ray-cast depth images: each of its additions labels a
// built scene right where the paper's reading does not, and its paper value turns it off.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <pcl/point_types.h>

#include "pcl_greenseg/common/labels.h"
#include "pcl_greenseg/common/parameters.h"
#include "pcl_greenseg/io/extrinsics.h"
#include "pcl_greenseg/io/parameters_io.h"
#include "pcl_greenseg/segmentation/greenseg_pipeline.h"
#include "ray_cast_scene.h"
#include "two_box_scene.h"

namespace pcl_greenseg::test {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZL>;

const PinholeImage kImage{320, 240, 280.0F, 159.5F, 119.5F};
const Eigen::Isometry3f kMount = fromXyzRpy(0.0, 0.0, 1.0, 0.0, 45.0, 0.0).cast<float>();

GreenSegResult segment(const std::vector<Box>& boxes, const GreenSegParameters& parameters,
                       SearchMethod search = SearchMethod::kOrganized, float noise_m = 0.0F) {
  GreenSegParameters p = parameters;
  p.search = search;
  GreenSegPipeline pipeline(p);
  pipeline.setExtrinsics(kMount);
  GreenSegResult result;
  pipeline.compute(renderDepth(kImage, kMount, boxes, {}, noise_m), result);
  return result;
}

struct Share {
  std::size_t points = 0, ground = 0;
  double ground_share() const { return points ? double(ground) / double(points) : 0.0; }
};

/// The finite points `where` selects, and how many of them are ground.
template <typename Where>
Share groundAmong(const GreenSegResult& result, Where where) {
  Share share;
  for (const auto& p : *result.cloud) {
    if (!std::isfinite(p.z) || !where(p)) continue;
    ++share.points;
    if (labelFromValue(p.label) == Label::kGround) ++share.ground;
  }
  return share;
}

/// Floor points (z ~ 0) in the box [x0, x1] x [y0, y1], and how many are ground.
Share floorIn(const GreenSegResult& result, float x0, float x1, float y0, float y1) {
  return groundAmong(result, [&](const pcl::PointXYZL& p) {
    return std::abs(p.z) <= 0.002F && p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1;
  });
}

/// Points higher than 1 cm (walls and tops of the boxes) that are ground.
std::size_t raisedGround(const GreenSegResult& result) {
  return groundAmong(result, [](const pcl::PointXYZL& p) { return p.z > 0.01F; }).ground;
}

// A tall box whose front wall faces the camera: the floor 1.5-3.5 cm in front of it has the
// wall in its 5 cm sphere.
const std::vector<Box> kTallBox = {{{1.0F, -0.1F, 0.0F}, {1.2F, 0.1F, 0.3F}}};

TEST(FieldProfile, TheFloorInFrontOfAWallIsGroundWithTheHaloStage) {
  const GreenSegResult paper = segment(kTallBox, profileParameters(Profile::kPaper));
  const GreenSegResult field = segment(kTallBox, profileParameters(Profile::kField));
  GreenSegParameters no_halo = profileParameters(Profile::kField);
  no_halo.halo_tolerance = 0.0;  // the paper's value
  const GreenSegResult without = segment(kTallBox, no_halo);

  const Share paper_halo = floorIn(paper, 0.965F, 0.985F, -0.08F, 0.08F);
  const Share field_halo = floorIn(field, 0.965F, 0.985F, -0.08F, 0.08F);
  const Share without_halo = floorIn(without, 0.965F, 0.985F, -0.08F, 0.08F);
  ASSERT_GT(paper_halo.points, 50U);
  EXPECT_LT(paper_halo.ground_share(), 0.5);
  EXPECT_LT(without_halo.ground_share(), 0.5);
  EXPECT_GE(field_halo.ground_share(), 0.9);
  // The wall's foot keeps its label: the wall stands right above it (halo_clearance).
  EXPECT_EQ(raisedGround(field), 0U);
  EXPECT_EQ(raisedGround(paper), 0U);
  // Open floor is ground either way.
  EXPECT_GE(floorIn(field, 0.6F, 0.8F, -0.3F, 0.3F).ground_share(), 0.99);
}

// A wall across the whole view cuts the floor in two, and a low wide box (6 cm) stands on
// the near side: the far floor is table the seed cannot reach, the box top a flat plane
// inside h_ground.
const std::vector<Box> kWallAndLowBox = {{{1.1F, -5.0F, 0.0F}, {1.15F, 5.0F, 0.25F}},
                                         {{0.55F, 0.15F, 0.0F}, {0.75F, 0.45F, 0.06F}}};

TEST(FieldProfile, FloorBeyondAWallIsGroundAndARaisedTopIsNot) {
  const GreenSegResult paper = segment(kWallAndLowBox, profileParameters(Profile::kPaper));
  const GreenSegResult field = segment(kWallAndLowBox, profileParameters(Profile::kField));
  GreenSegParameters seed_only = profileParameters(Profile::kField);
  seed_only.component_band = 0.0;  // the paper's value
  const GreenSegResult without = segment(kWallAndLowBox, seed_only);

  const Share paper_far = floorIn(paper, 1.6F, 2.3F, -0.5F, 0.5F);
  ASSERT_GT(paper_far.points, 500U);
  EXPECT_EQ(paper_far.ground, 0U);
  EXPECT_EQ(floorIn(without, 1.6F, 2.3F, -0.5F, 0.5F).ground, 0U);
  EXPECT_GE(floorIn(field, 1.6F, 2.3F, -0.5F, 0.5F).ground_share(), 0.95);
  EXPECT_EQ(raisedGround(field), 0U);
  EXPECT_GE(floorIn(field, 0.8F, 1.0F, -0.3F, 0.1F).ground_share(), 0.99);
}

/// 16 boxes in a 4 x 4 grid with 8-10 cm strips of table between them, every other one a low
/// wide box (5-12 cm), and in front a 6 cm slab wider than the view, nearer the camera than
/// any free table: its top is the candidate closest to the robot.
std::vector<Box> clutter() {
  std::vector<Box> boxes;
  const float heights[4] = {0.25F, 0.05F, 0.18F, 0.12F};
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column) {
      const float x0 = 0.95F + 0.28F * row, y0 = -0.56F + 0.28F * column;
      const float h = heights[(row + column) % 4];
      boxes.push_back({{x0, y0, 0.0F}, {x0 + 0.19F, y0 + 0.2F, h}});
    }
  boxes.push_back({{0.3F, -3.0F, 0.0F}, {0.72F, 3.0F, 0.06F}});
  return boxes;
}

/// Floor points outside every box footprint (by `margin`) and how many are ground.
Share freeFloor(const GreenSegResult& result, const std::vector<Box>& boxes, float margin) {
  Share share;
  for (const auto& p : *result.cloud) {
    if (!std::isfinite(p.z) || std::abs(p.z) > 0.002F || labelFromValue(p.label) == Label::kUnknown)
      continue;
    bool near_box = false;
    for (const Box& b : boxes)
      near_box = near_box || (p.x > b.lo.x() - margin && p.x < b.hi.x() + margin &&
                              p.y > b.lo.y() - margin && p.y < b.hi.y() + margin);
    if (near_box) continue;
    ++share.points;
    if (labelFromValue(p.label) == Label::kGround) ++share.ground;
  }
  return share;
}

TEST(FieldProfile, ClutterWithStripsOfTableAndASlabNearTheCamera) {
  const std::vector<Box> boxes = clutter();
  const GreenSegResult paper = segment(boxes, profileParameters(Profile::kPaper));
  const GreenSegResult field = segment(boxes, profileParameters(Profile::kField));
  // The visible table: every processed floor point, and the table beyond the halo.
  const Share paper_all = freeFloor(paper, boxes, 0.0F), field_all = freeFloor(field, boxes, 0.0F);
  ASSERT_GT(field_all.points, 5000U);
  EXPECT_GE(field_all.ground_share(), 0.9) << field_all.ground << " of " << field_all.points;
  EXPECT_LT(paper_all.ground_share(), 0.1);  // the slab top is the region: 0 of 30k
  // No point of a raised top is ground, and no wall point above max_step.
  std::size_t top_points = 0, top_ground = 0, wall_ground = 0;
  for (const auto& p : *field.cloud) {
    if (!std::isfinite(p.z)) continue;
    const bool ground = labelFromValue(p.label) == Label::kGround;
    for (const Box& b : boxes) {
      if (p.x < b.lo.x() - 0.002F || p.x > b.hi.x() + 0.002F || p.y < b.lo.y() - 0.002F ||
          p.y > b.hi.y() + 0.002F || p.z < 0.01F)
        continue;
      if (std::abs(p.z - b.hi.z()) < 0.002F) {
        ++top_points;
        top_ground += ground;
      } else if (p.z > 0.02F) {
        wall_ground += ground;
      }
    }
  }
  EXPECT_GT(top_points, 10000U);
  EXPECT_EQ(top_ground, 0U);
  EXPECT_EQ(wall_ground, 0U);
}

// An open box 3.5 cm high with thin walls and a floor 1 cm above the table: across its front
// wall the first floor point seen inside is within r_g of the table in front of it.
const std::vector<Box> kOpenBox = {{{1.0F, -0.1F, 0.0F}, {1.005F, 0.1F, 0.035F}},
                                   {{1.195F, -0.1F, 0.0F}, {1.2F, 0.1F, 0.035F}},
                                   {{1.0F, -0.1F, 0.0F}, {1.2F, -0.095F, 0.035F}},
                                   {{1.0F, 0.095F, 0.0F}, {1.2F, 0.1F, 0.035F}},
                                   {{1.005F, -0.095F, 0.0F}, {1.195F, 0.095F, 0.01F}}};

TEST(FieldProfile, TheFloorOfAnOpenBoxIsNotJoinedAcrossItsWall) {
  const auto insideGround = [](const GreenSegResult& result) {
    return groundAmong(result, [](const pcl::PointXYZL& p) {
      return std::abs(p.z - 0.01F) <= 0.002F && p.x >= 1.01F && p.x <= 1.19F &&
             std::abs(p.y) <= 0.09F;
    });
  };
  GreenSegParameters no_gap = profileParameters(Profile::kField);
  no_gap.gap_height = 0.0;  // the paper's value
  const Share joined = insideGround(segment(kOpenBox, no_gap));
  const Share field = insideGround(segment(kOpenBox, profileParameters(Profile::kField)));
  ASSERT_GT(field.points, 300U);
  EXPECT_GT(joined.ground_share(), 0.5);
  EXPECT_EQ(field.ground, 0U);
}

// A concrete corridor 5 cm above the floor beside it takes most of the view (y < 0.7 m);
// the lower floor is a strip along its right edge, cut from it by the step (max_step).
// On the corridor stands a box 7 cm high. The corridor is the reference (the lowest of the
// large components): the strip lies below it, outside a 2 cm band on both sides (the plane
// Eq. 7 fits to both tilts towards the strip: 3.1 cm below in delta).
const std::vector<Box> kCorridorAndLowerFloor = {{{-1.0F, -5.0F, 0.0F}, {4.0F, 0.7F, 0.05F}},
                                                 {{1.2F, -0.3F, 0.05F}, {1.4F, -0.1F, 0.12F}}};

TEST(FieldProfile, FloorLowerThanTheReferenceIsGroundAndATopOnItIsNot) {
  const GreenSegParameters field = profileParameters(Profile::kField);
  ASSERT_GT(field.component_depth, field.component_band);
  GreenSegParameters both_sides = field;
  both_sides.component_depth = 0.0;  // the paper's value: the band on both sides
  const GreenSegResult with_depth = segment(kCorridorAndLowerFloor, field);
  const GreenSegResult without = segment(kCorridorAndLowerFloor, both_sides);
  const Share strip = floorIn(with_depth, 0.8F, 2.4F, 0.75F, 3.0F);
  ASSERT_GT(strip.points, 2000U);
  EXPECT_GE(strip.ground_share(), 0.9) << strip.ground << " of " << strip.points;
  EXPECT_LT(floorIn(without, 0.8F, 2.4F, 0.75F, 3.0F).ground_share(), 0.05);
  const auto corridorAndTop = [](const GreenSegResult& result, Share& corridor) {
    std::size_t top_ground = 0;
    for (const auto& p : *result.cloud) {
      if (!std::isfinite(p.z) || labelFromValue(p.label) == Label::kUnknown) continue;
      const bool ground = labelFromValue(p.label) == Label::kGround;
      if (std::abs(p.z - 0.12F) < 0.002F) top_ground += ground;
      if (std::abs(p.z - 0.05F) < 0.002F && p.y < 0.6F && (p.x < 1.1F || p.x > 1.5F)) {
        ++corridor.points;
        corridor.ground += ground;
      }
    }
    return top_ground;
  };
  Share corridor;
  EXPECT_EQ(corridorAndTop(with_depth, corridor), 0U);  // 7 cm above the reference
  ASSERT_GT(corridor.points, 10000U);
  EXPECT_GE(corridor.ground_share(), 0.95);
}

TEST(FieldProfile, TheKdTreeAndVoxelPathsAcceptTheFarFloorToo) {
  for (const SearchMethod search : {SearchMethod::kKdTree, SearchMethod::kVoxel}) {
    const GreenSegResult field =
        segment(kWallAndLowBox, profileParameters(Profile::kField), search);
    EXPECT_GE(floorIn(field, 1.6F, 2.3F, -0.5F, 0.5F).ground_share(), 0.95) << toString(search);
    EXPECT_EQ(raisedGround(field), 0U) << toString(search);
  }
}

// A D435-like mount (0.5 m up, 30 deg down) over a bare floor: at 2.3-2.38 m a sphere of
// r = 5 cm holds about pi r^2 f^2 h / d^3 = 21-24 floor samples, fewer than n_neighbors =
// 30 although the floor is perfectly flat; the image rows are still closer than r there
// (beyond 2.4 m they are not, and no threshold makes a normal of one row).
const Eigen::Isometry3f kLowMount = fromXyzRpy(0.0, 0.0, 0.5, 0.0, 30.0, 0.0).cast<float>();

GreenSegResult segmentFrom(const Eigen::Isometry3f& mount, const std::vector<Box>& boxes,
                           const GreenSegParameters& parameters) {
  GreenSegPipeline pipeline(parameters);
  pipeline.setExtrinsics(mount);
  GreenSegResult result;
  pipeline.compute(renderDepth(kImage, mount, boxes), result);
  return result;
}

TEST(FieldProfile, TheSparseFarFloorIsGroundWhenTheNeighbourCountFollowsTheDensity) {
  const GreenSegParameters paper = profileParameters(Profile::kPaper);
  GreenSegParameters density = paper;
  density.density_fill = profileParameters(Profile::kField).density_fill;
  ASSERT_GT(density.density_fill, 0.0);
  const GreenSegResult with_paper = segmentFrom(kLowMount, {}, paper);
  const GreenSegResult with_density = segmentFrom(kLowMount, {}, density);
  const Share paper_far = floorIn(with_paper, 2.3F, 2.38F, -0.5F, 0.5F);
  ASSERT_GT(paper_far.points, 150U);
  EXPECT_LT(paper_far.ground_share(), 0.5);
  EXPECT_GE(floorIn(with_density, 2.3F, 2.38F, -0.5F, 0.5F).ground_share(), 0.95);
  // Where the floor is dense (density_fill E_i >= 30 up to about 1.65 m), the threshold
  // stays n_neighbors: the same labels.
  EXPECT_GE(floorIn(with_paper, 0.9F, 1.5F, -0.3F, 0.3F).ground_share(), 0.99);
  EXPECT_GE(floorIn(with_density, 0.9F, 1.5F, -0.3F, 0.3F).ground_share(), 0.99);
  std::size_t near_differences = 0;
  for (std::size_t i = 0; i < with_paper.cloud->size(); ++i) {
    const auto& a = (*with_paper.cloud)[i];
    if (std::isfinite(a.x) && a.x < 1.5F && a.label != (*with_density.cloud)[i].label)
      ++near_differences;
  }
  EXPECT_EQ(near_differences, 0U);
  // The lattice path takes the same per-point threshold after its own estimate.
  GreenSegParameters lattice = density;
  lattice.search = SearchMethod::kLattice;
  GreenSegParameters lattice_paper = paper;
  lattice_paper.search = SearchMethod::kLattice;
  EXPECT_GE(floorIn(segmentFrom(kLowMount, {}, lattice), 2.3F, 2.38F, -0.5F, 0.5F).ground_share(),
            0.95);
  EXPECT_LT(
      floorIn(segmentFrom(kLowMount, {}, lattice_paper), 2.3F, 2.38F, -0.5F, 0.5F).ground_share(),
      0.5);
}

// The floor beyond the wall of kWallAndLowBox, seen from kMount, holds about 5000 points over
// more than a square metre. Sized by points it needs min_component_points; by area the same
// threshold in points no longer matters, only min_component_area.
TEST(FieldProfile, ComponentsAreSizedByTheirAreaWhenMinComponentAreaIsSet) {
  const GreenSegParameters field = profileParameters(Profile::kField);
  ASSERT_GT(field.min_component_area, 0.0);
  GreenSegParameters by_points = field;
  by_points.min_component_area = 0.0;  // the paper's value: min_component_points decides
  by_points.min_component_points = 20000;
  GreenSegParameters by_area = field;
  by_area.min_component_points = 20000;
  const GreenSegResult points = segment(kWallAndLowBox, by_points);
  const GreenSegResult area = segment(kWallAndLowBox, by_area);
  const Share far = floorIn(points, 1.6F, 2.3F, -0.5F, 0.5F);
  ASSERT_GT(far.points, 500U);
  EXPECT_EQ(far.ground, 0U);
  EXPECT_GE(floorIn(area, 1.6F, 2.3F, -0.5F, 0.5F).ground_share(), 0.95);
  EXPECT_EQ(raisedGround(area), 0U);  // the low box's top stays a raised component
  // A minimum area larger than the far floor's leaves it out again.
  by_area.min_component_area = 50.0;
  EXPECT_EQ(floorIn(segment(kWallAndLowBox, by_area), 1.6F, 2.3F, -0.5F, 0.5F).ground, 0U);
}

// A hose 2.5 cm thick lying across the view 1.5 m ahead, sunk 5 mm into the floor (its round
// section in 1 mm slabs), in a noisy depth image: the floor in front hides the hose's far
// side, so the sphere of a point on its top holds the hose and the floor before it, and its
// normal tilts by 14-25 degrees while its kappa stays near kappa_max.
constexpr float kHoseX = 1.5F, kHoseRadius = 0.0125F, kHoseVisible = 0.02F;
const std::vector<Box> kHose = [] {
  constexpr float kSlab = 0.001F;
  std::vector<Box> slabs;
  for (float z = 0.0F; z < kHoseVisible; z += kSlab) {
    const float above_axis = z + 0.5F * kSlab - (kHoseVisible - kHoseRadius);
    const float half =
        std::sqrt(std::max(0.0F, kHoseRadius * kHoseRadius - above_axis * above_axis));
    slabs.push_back({{kHoseX - half, -0.4F, z}, {kHoseX + half, 0.4F, z + kSlab}});
  }
  return slabs;
}();
constexpr float kHoseNoise = 0.003F;

GreenSegResult segmentHose(const GreenSegParameters& p, SearchMethod search,
                           const std::vector<Box>& boxes = kHose) {
  return segment(boxes, p, search, kHoseNoise);
}

/// Points of the hose more than raised_height (1 cm) above the floor, and how many are ground.
Share raisedHose(const GreenSegResult& result) {
  return groundAmong(result, [](const pcl::PointXYZL& p) {
    return p.z >= 0.011F && std::abs(p.x - kHoseX) <= kHoseRadius;
  });
}

TEST(FieldProfile, AHoseOnTheFloorIsNotGroundWithTheRaisedRule) {
  const GreenSegParameters field = profileParameters(Profile::kField);
  GreenSegParameters without = field;
  without.raised_rho_min = 0.0;  // the paper's value
  const GreenSegResult with_rule = segmentHose(field, SearchMethod::kOrganized);
  const GreenSegResult without_rule = segmentHose(without, SearchMethod::kOrganized);
  const Share a = raisedHose(with_rule), b = raisedHose(without_rule);
  ASSERT_GT(a.points, 200U);
  EXPECT_GT(b.ground_share(), 0.4);   // the halo's rescues and the flank that passes rho_min
  EXPECT_LT(a.ground_share(), 0.15);  // measured 28 of 263, 145 without the rule
  // The box path: a box smooths the hose into the floor's plane, so its raised points take
  // their own spheres under the rule (measured 122 of 263 ground; 261 when they took boxes).
  EXPECT_LT(raisedHose(segmentHose(field, SearchMethod::kBox)).ground_share(), 0.6);
  // The floor on both sides, up to the hose's foot, stays ground.
  for (const GreenSegResult* r : {&with_rule, &without_rule}) {
    EXPECT_GE(floorIn(*r, 1.0F, kHoseX - 0.02F, -0.3F, 0.3F).ground_share(), 0.99);
    EXPECT_GE(floorIn(*r, kHoseX + 0.05F, 2.5F, -0.3F, 0.3F).ground_share(), 0.99);
  }
}

// A ramp rising 20 degrees (rho 0.94, under raised_rho_min) from the floor to 4 cm, 1.2 m
// ahead, in 1 mm steps finer than a pixel there: flat, as a floor the sensor bends near the
// image's corners is, so the raised rule leaves it alone.
const std::vector<Box> kRamp = [] {
  constexpr float kStep = 0.001F, kSlope = 0.364F;  // tan 20 degrees
  std::vector<Box> steps;
  for (float z = 0.0F; z < 0.04F; z += kStep)
    steps.push_back({{1.2F + z / kSlope, -0.4F, z}, {1.5F, 0.4F, z + kStep}});
  return steps;
}();

TEST(FieldProfile, AFlatRampAboveThePlaneStaysGroundWithTheRaisedRule) {
  const GreenSegParameters field = profileParameters(Profile::kField);
  GreenSegParameters any_kappa = field;
  any_kappa.raised_kappa = 0.0;  // every raised point with rho < raised_rho_min rejected
  const auto rampGround = [](const GreenSegParameters& p) {
    return groundAmong(segmentHose(p, SearchMethod::kOrganized, kRamp),
                       [](const pcl::PointXYZL& q) {
                         return q.z >= 0.012F && q.z <= 0.035F && std::abs(q.y) <= 0.3F;
                       });
  };
  const Share kept = rampGround(field), lost = rampGround(any_kappa);
  ASSERT_GT(kept.points, 300U);
  EXPECT_GE(kept.ground_share(), 0.98);  // measured 1074 of 1074
  EXPECT_LT(lost.ground_share(), 0.1);   // 5: the rule without its kappa would take the ramp
}

TEST(FieldProfile, TheRaisedRuleKeepsTheOrganizedPathExact) {
  // Table 2 and the raised rule alone, so that the kd-tree reference has the same stages.
  GreenSegParameters raised;
  raised.raised_rho_min = profileParameters(Profile::kField).raised_rho_min;
  for (const auto* scene : {&kHose, &kRamp}) {
    const GreenSegResult reference = segmentHose(raised, SearchMethod::kKdTree, *scene);
    const GreenSegResult organized = segmentHose(raised, SearchMethod::kOrganized, *scene);
    ASSERT_EQ(organized.search, "organized") << organized.search_note;
    ASSERT_EQ(organized.cloud->size(), reference.cloud->size());
    EXPECT_EQ(two_box::agreementOf(organized, reference).same, 1.0);
    EXPECT_GT(organized.exact_points, 0U);
  }
  // The rule decides some of these labels: without it the hose keeps more ground.
  const GreenSegResult paper = segmentHose(GreenSegParameters(), SearchMethod::kKdTree);
  const GreenSegResult rule = segmentHose(raised, SearchMethod::kKdTree);
  EXPECT_GT(raisedHose(paper).ground, raisedHose(rule).ground);
}

TEST(FieldProfile, SameLabelsOnEveryRun) {
  const GreenSegParameters field = profileParameters(Profile::kField);
  const GreenSegResult a = segment(kTallBox, field), b = segment(kTallBox, field);
  ASSERT_EQ(a.cloud->size(), b.cloud->size());
  for (std::size_t i = 0; i < a.cloud->size(); ++i)
    ASSERT_EQ((*a.cloud)[i].label, (*b.cloud)[i].label);
  EXPECT_EQ(a.cloud->width, 320U);
  EXPECT_EQ(a.cloud->height, 240U);
}

TEST(Profiles, PaperIsTable2AndFieldTurnsOnItsAdditions) {
  EXPECT_EQ(toYaml(profileParameters(Profile::kPaper)), toYaml(GreenSegParameters()));
  const GreenSegParameters field = profileParameters(Profile::kField);
  EXPECT_DOUBLE_EQ(field.max_step, 0.02);
  EXPECT_DOUBLE_EQ(field.halo_tolerance, 0.01);
  EXPECT_DOUBLE_EQ(field.component_band, 0.02);
  EXPECT_DOUBLE_EQ(field.raised_rho_min, 0.97);
  EXPECT_EQ(validate(field), "");
  // Only the additions differ from Table 2.
  GreenSegParameters back = field;
  back.max_step = 0.0;
  back.halo_tolerance = 0.0;
  back.component_band = 0.0;
  back.min_component_points = GreenSegParameters().min_component_points;
  back.halo_clearance = GreenSegParameters().halo_clearance;
  back.gap_height = 0.0;
  back.min_component_area = 0.0;
  back.density_fill = 0.0;
  back.component_depth = 0.0;
  back.raised_rho_min = 0.0;
  EXPECT_EQ(toYaml(back), toYaml(GreenSegParameters()));
  Profile parsed = Profile::kPaper;
  EXPECT_TRUE(fromString("field", parsed));
  EXPECT_EQ(parsed, Profile::kField);
  EXPECT_FALSE(fromString("Field", parsed));
  EXPECT_EQ(toString(Profile::kPaper), "paper");
}

TEST(Profiles, NegativeAdditionsAreRejected) {
  GreenSegParameters p;
  p.halo_tolerance = -0.01;
  EXPECT_NE(validate(p).find("halo_tolerance"), std::string::npos);
  p = GreenSegParameters();
  p.component_band = std::nan("");
  EXPECT_NE(validate(p).find("component_band"), std::string::npos);
  p = GreenSegParameters();
  p.min_component_points = 0;
  EXPECT_NE(validate(p).find("min_component_points"), std::string::npos);
  p = GreenSegParameters();
  p.min_component_area = -1.0;
  EXPECT_NE(validate(p).find("min_component_area"), std::string::npos);
  p = GreenSegParameters();
  p.density_fill = 1.5;
  EXPECT_NE(validate(p).find("density_fill"), std::string::npos);
  p = GreenSegParameters();
  p.component_depth = -0.01;
  EXPECT_NE(validate(p).find("component_depth"), std::string::npos);
  p = GreenSegParameters();
  p.raised_rho_min = 1.5;
  EXPECT_NE(validate(p).find("raised_rho_min"), std::string::npos);
  p = GreenSegParameters();
  p.raised_height = -0.01;
  EXPECT_NE(validate(p).find("raised_height"), std::string::npos);
  p = GreenSegParameters();
  p.raised_kappa = std::nan("");
  EXPECT_NE(validate(p).find("raised_kappa"), std::string::npos);
}

}  // namespace
}  // namespace pcl_greenseg::test
