#include "pcl_greenseg/common/parameters.h"

#include <cmath>
#include <sstream>

namespace pcl_greenseg {

namespace {

bool positiveFinite(double value) { return std::isfinite(value) && value > 0.0; }

std::string describe(const char* name, double value, const char* requirement) {
  std::ostringstream line;
  line << "parameter " << name << " = " << value << " must be " << requirement;
  return line.str();
}

}  // namespace

std::string validate(const GreenSegParameters& p) {
  if (!positiveFinite(p.max_surface_height))
    return describe("max_surface_height", p.max_surface_height, "> 0");
  if (!(std::isfinite(p.max_incline) && p.max_incline >= 0.0 && p.max_incline < 90.0))
    return describe("max_incline", p.max_incline, "in [0, 90) degrees");
  if (!positiveFinite(p.robot_height)) return describe("robot_height", p.robot_height, "> 0");
  if (p.robot_height <= p.max_surface_height)
    return describe("robot_height", p.robot_height, "> max_surface_height");
  if (p.n_neighbors < 3) return describe("n_neighbors", p.n_neighbors, ">= 3");
  if (!positiveFinite(p.r_neighbors)) return describe("r_neighbors", p.r_neighbors, "> 0");
  if (!(std::isfinite(p.rho_min) && p.rho_min > 0.0 && p.rho_min <= 1.0))
    return describe("rho_min", p.rho_min, "in (0, 1]");
  if (!(std::isfinite(p.kappa_max) && p.kappa_max >= 0.0 && p.kappa_max <= 1.0 / 3.0))
    return describe("kappa_max", p.kappa_max, "in [0, 1/3]");
  if (!positiveFinite(p.r_growing)) return describe("r_growing", p.r_growing, "> 0");
  if (!(std::isfinite(p.min_distance_filtered) && p.min_distance_filtered >= 0.0))
    return describe("min_distance_filtered", p.min_distance_filtered, ">= 0");
  if (!(std::isfinite(p.max_distance_filtered) &&
        p.max_distance_filtered > p.min_distance_filtered))
    return describe("max_distance_filtered", p.max_distance_filtered, "> min_distance_filtered");
  if (!(std::isfinite(p.radial_min_distance) && p.radial_min_distance >= 0.0))
    return describe("radial_min_distance", p.radial_min_distance, ">= 0");
  if (p.ransac_iterations < 1) return describe("ransac_iterations", p.ransac_iterations, ">= 1");
  if (!(std::isfinite(p.ransac_confidence) && p.ransac_confidence > 0.0 &&
        p.ransac_confidence <= 1.0))
    return describe("ransac_confidence", p.ransac_confidence, "in (0, 1]");
  if (p.plane_refinement_iterations < 1)
    return describe("plane_refinement_iterations", p.plane_refinement_iterations, ">= 1");
  if (!(std::isfinite(p.gpf_lpr_fraction) && p.gpf_lpr_fraction > 0.0 && p.gpf_lpr_fraction <= 1.0))
    return describe("gpf_lpr_fraction", p.gpf_lpr_fraction, "in (0, 1]");
  if (!(std::isfinite(p.gpf_seed_threshold) && p.gpf_seed_threshold >= 0.0))
    return describe("gpf_seed_threshold", p.gpf_seed_threshold, ">= 0");
  if (p.gpf_iterations < 1) return describe("gpf_iterations", p.gpf_iterations, ">= 1");
  if (p.plane_max_samples < 3) return describe("plane_max_samples", p.plane_max_samples, ">= 3");
  if (!(std::isfinite(p.seed_band) && p.seed_band >= 0.0))
    return describe("seed_band", p.seed_band, ">= 0");
  if (!(std::isfinite(p.max_step) && p.max_step >= 0.0))
    return describe("max_step", p.max_step, ">= 0 (0 = no limit)");
  if (!(std::isfinite(p.kappa_noise) && p.kappa_noise >= 0.0))
    return describe("kappa_noise", p.kappa_noise, ">= 0");
  if (!(std::isfinite(p.halo_tolerance) && p.halo_tolerance >= 0.0))
    return describe("halo_tolerance", p.halo_tolerance, ">= 0 (0 = off)");
  if (!(std::isfinite(p.halo_clearance) && p.halo_clearance >= 0.0))
    return describe("halo_clearance", p.halo_clearance, ">= 0");
  if (!(std::isfinite(p.component_band) && p.component_band >= 0.0))
    return describe("component_band", p.component_band, ">= 0 (0 = the seed's component only)");
  if (!(std::isfinite(p.raised_rho_min) && p.raised_rho_min >= 0.0 && p.raised_rho_min <= 1.0))
    return describe("raised_rho_min", p.raised_rho_min, "in [0, 1] (0 = off)");
  if (!(std::isfinite(p.raised_height) && p.raised_height >= 0.0))
    return describe("raised_height", p.raised_height, ">= 0");
  if (!(std::isfinite(p.raised_kappa) && p.raised_kappa >= 0.0))
    return describe("raised_kappa", p.raised_kappa, ">= 0");
  if (!(std::isfinite(p.component_depth) && p.component_depth >= 0.0))
    return describe("component_depth", p.component_depth, ">= 0 (0 = the band on both sides)");
  if (!(std::isfinite(p.gap_height) && p.gap_height >= 0.0))
    return describe("gap_height", p.gap_height, ">= 0 (0 = off)");
  if (!(std::isfinite(p.min_component_area) && p.min_component_area >= 0.0))
    return describe("min_component_area", p.min_component_area, ">= 0 (0 = count points)");
  if (!(std::isfinite(p.density_fill) && p.density_fill >= 0.0 && p.density_fill <= 1.0))
    return describe("density_fill", p.density_fill, "in [0, 1] (0 = n_neighbors everywhere)");
  if (p.min_component_points < 1)
    return describe("min_component_points", p.min_component_points, ">= 1");
  if (p.box_boundary < 0 || p.box_boundary > 8)
    return describe("box_boundary", p.box_boundary, "in [0, 8] pixels (0 = off)");
  if (p.box_passes < 1 || p.box_passes > 64)
    return describe("box_passes", p.box_passes, "in [1, 64]");
  if (p.box_reject_passes < 1 || p.box_reject_passes > 64)
    return describe("box_reject_passes", p.box_reject_passes, "in [1, 64]");
  if (p.decimation < 1 || p.decimation > 4)
    return describe("decimation", p.decimation, "in [1, 4] (1 = every pixel)");
  if (p.decimation_rows < 0 || p.decimation_rows > 64)
    return describe("decimation_rows", p.decimation_rows, "in [0, 64] (0 = off)");
  if (p.decimation_boundary < 0 || p.decimation_boundary > 2)
    return describe("decimation_boundary", p.decimation_boundary, "0 (off), 1 or 2");
  if (p.frame_threads < 0 || p.frame_threads > 256)
    return describe("frame_threads", p.frame_threads, "in [0, 256] (0 = one per hardware thread)");
  return {};
}

GreenSegParameters profileParameters(Profile profile) {
  GreenSegParameters p;
  if (profile == Profile::kField) {
    p.max_step = 0.02;        // a flat top lower than r_g is not joined through its rim
    p.halo_tolerance = 0.01;  // the table around an object keeps its own surface
    p.halo_clearance = 0.01;
    // Islands of table between objects lie at the main floor's height to within the sensor
    // noise; a raised top 5 cm or more above it does not. 2000 points: about 20 x 20 cm of
    // table seen obliquely at 1.5 m by a VGA camera, a patch a robot could use; the table
    // seen through an open ring or cup is less.
    p.component_band = 0.02;
    p.min_component_points = 2000;
    // Every candidate component below the floor's: Eq. 6 keeps candidates within h_ground.
    p.component_depth = p.max_surface_height;
    p.gap_height = 0.02;  // as max_step: what the robot cannot tell from the floor
    // Half the samples a sphere of r can hold at the point's depth and angle: a D435's
    // floor at 2.5-3 m holds 20-40 (far fewer than a table at 1 m), and holes and depth
    // noise take about half.
    p.density_fill = 0.5;
    // The 2000 points above, seen at 1.5 m, cover about 0.04 m^2; by area the same patch
    // counts as much at 3 m, where it holds a tenth of the points.
    p.min_component_area = 0.04;
    // A hose 2.5 cm thick on the floor at 1.2-2 m keeps rho 0.90-0.97 and kappa 0.03-0.05,
    // just under kappa_max; the floor beside it rho 0.98-1.0 (the simulated greenhouse, turn).
    p.raised_rho_min = 0.97;
  }
  return p;
}

GreenSegParameters realTimeParameters(GreenSegParameters p) {
  p.search = SearchMethod::kBox;
  p.decimation = 2;
  // Stems and edges too thin for a sample decide on their own spheres, and so does the ring
  // of ground around every rejection: the trials' missed obstacles within 0.04 points of
  // the exact path's (rows 0.14 %; the boundary test alone 0.24 %, neither 0.35 %, the exact
  // path 0.10 %), for 2.5-3 ms a greenhouse frame and about 0.3 ms at 640x480.
  p.decimation_boundary = 2;
  // The box boundary pass rejects ground beside newly rejected points for two rounds, not
  // eight: the later rejections fall where the boundary test already decides the pixels on
  // their own spheres (turn's mean IoU 0.530 against 0.510). Its later rounds still give
  // back the ground beside points a sphere accepted (learn frames 0.913 against 0.909).
  p.box_reject_passes = 2;
  return p;
}

std::string toString(Profile profile) { return profile == Profile::kField ? "field" : "paper"; }

bool fromString(const std::string& text, Profile& out) {
  if (text == "paper")
    out = Profile::kPaper;
  else if (text == "field")
    out = Profile::kField;
  else
    return false;
  return true;
}

std::string toString(PlaneMethod method) { return method == PlaneMethod::kGpf ? "gpf" : "ransac"; }
std::string toString(HeightReference reference) {
  return reference == HeightReference::kBaseLink ? "base_link" : "plane";
}
std::string toString(DistanceReference reference) {
  return reference == DistanceReference::kRange ? "range" : "camera_depth";
}
std::string toString(SeedRule rule) { return rule == SeedRule::kClosest ? "closest" : "band"; }

std::string toString(SearchMethod method) {
  switch (method) {
    case SearchMethod::kOrganized:
      return "organized";
    case SearchMethod::kKdTree:
      return "kdtree";
    case SearchMethod::kLattice:
      return "lattice";
    case SearchMethod::kBox:
      return "box";
    case SearchMethod::kVoxel:
      return "voxel";
    case SearchMethod::kAuto:
      break;
  }
  return "auto";
}

bool fromString(const std::string& text, PlaneMethod& out) {
  if (text == "ransac")
    out = PlaneMethod::kRansac;
  else if (text == "gpf")
    out = PlaneMethod::kGpf;
  else
    return false;
  return true;
}
bool fromString(const std::string& text, HeightReference& out) {
  if (text == "plane")
    out = HeightReference::kPlane;
  else if (text == "base_link")
    out = HeightReference::kBaseLink;
  else
    return false;
  return true;
}
bool fromString(const std::string& text, DistanceReference& out) {
  if (text == "camera_depth")
    out = DistanceReference::kCameraDepth;
  else if (text == "range")
    out = DistanceReference::kRange;
  else
    return false;
  return true;
}
bool fromString(const std::string& text, SeedRule& out) {
  if (text == "closest")
    out = SeedRule::kClosest;
  else if (text == "band")
    out = SeedRule::kBand;
  else
    return false;
  return true;
}

bool fromString(const std::string& text, SearchMethod& out) {
  if (text == "auto")
    out = SearchMethod::kAuto;
  else if (text == "organized")
    out = SearchMethod::kOrganized;
  else if (text == "kdtree")
    out = SearchMethod::kKdTree;
  else if (text == "lattice")
    out = SearchMethod::kLattice;
  else if (text == "box")
    out = SearchMethod::kBox;
  else if (text == "voxel")
    out = SearchMethod::kVoxel;
  else
    return false;
  return true;
}

}  // namespace pcl_greenseg
