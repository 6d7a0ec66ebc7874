#pragma once

#include <cstdint>
#include <string>

namespace pcl_greenseg {

/// How the global ground plane is found before the Eq. 7 refinement.
enum class PlaneMethod {
  kRansac,  ///< RANSAC with the horizontal prior (what the paper's results credit)
  kGpf,     ///< Ground Plane Fitting: lowest-point representative seeds (the method section)
};

/// What Eq. 6's "z" is when splitting non-ground points into obstacle / above / noise.
enum class HeightReference {
  kPlane,     ///< signed distance delta to the fitted plane (robust to mount error and slopes)
  kBaseLink,  ///< the base_link z coordinate, as Eq. 6 is literally written
};

/// Which distance min/max_distance_filtered (Table 2) are applied to.
enum class DistanceReference {
  kCameraDepth,  ///< depth along the optical axis (optical z), as a depth camera reports it
  kRange,        ///< Euclidean distance from the camera centre
};

/// How the region-growing seed of Eq. 17 is chosen.
enum class SeedRule {
  kClosest,  ///< Eq. 17 exactly: the candidate closest to the robot in the xy plane
  kBand,     ///< the connected component with most candidates within seed_band of the closest
};

/// Where the neighbourhood work (Eqs. 10-12, 15 and 17-19) finds its neighbours.
enum class SearchMethod {
  kAuto,       ///< kOrganized for organized pinhole clouds, kVoxel otherwise
  kOrganized,  ///< the image grid of an organized cloud (the fast path)
  kKdTree,     ///< a kd-tree over P_valid: the exact sphere of Eq. 10 (the reference path)
  /// the image grid, normals estimated per lattice cell (LatticeLocalSurfaceEstimation):
  /// the real-time path, whose contract is its measured agreement, not bit-exactness
  kLattice,
  /// the image grid, normals from depth-gated box sums (BoxLocalSurfaceEstimation): the
  /// real-time path, by measured agreement with kOrganized
  kBox,
  /// 1 cm voxels of P_valid and of the candidates (VoxelLocalSurfaceEstimation,
  /// VoxelSeededRegionGrowing): the fast path for clouds without a pixel grid, by measured
  /// agreement with the kd-tree reference
  kVoxel,
};

/// What happens to base ground rejected by the verification stage (Eq. 21, "obstacle or
/// noise depending on kappa"): points whose neighbourhood is too sparse for a normal
/// (|N_i| < n_neighbors, Sec. 3.2.1) are noise; others are noise when kappa > kappa_noise
/// (isotropic scatter, kappa -> 1/3) and obstacle otherwise.
struct GreenSegParameters {
  // ---- Table 2 of the paper ---------------------------------------------------------
  double max_surface_height = 0.12;    ///< h_ground [m]: plane tolerance (Eqs. 6, 18)
  double max_incline = 30.0;           ///< theta_max [deg]: horizontal prior (Eqs. 4, 6)
  double robot_height = 0.5;           ///< H_robot [m]: obstacle / above boundary (Eq. 6)
  int n_neighbors = 30;                ///< minimum |N_i| for a local normal (Sec. 3.2.1)
  double r_neighbors = 0.05;           ///< r [m]: neighbourhood radius (Eq. 10)
  double rho_min = 0.90;               ///< rho_min: normal consistency (Eq. 14)
  double kappa_max = 0.05;             ///< kappa_max: curvature threshold (Eq. 16)
  double r_growing = 0.05;             ///< r_g [m]: region-growing adjacency (Eq. 18)
  double max_distance_filtered = 3.0;  ///< [m] farthest distance kept (see distance_reference)
  double min_distance_filtered = 0.3;  ///< [m] nearest distance kept (see distance_reference)

  // ---- Eq. 2 ---------------------------------------------------------------------------
  double radial_min_distance = 0.3;  ///< d_min [m] on sqrt(x^2 + y^2) in base_link

  // ---- implementation choices ----------------------------------------------------------
  DistanceReference distance_reference = DistanceReference::kCameraDepth;
  PlaneMethod plane_method = PlaneMethod::kRansac;
  HeightReference height_reference = HeightReference::kPlane;
  int ransac_iterations = 500;  ///< RANSAC hypotheses at most
  /// Stop once a hypothesis of only ground points has been drawn with this probability,
  /// judged from the best inlier share so far (the standard adaptive count); 1 = always
  /// ransac_iterations. The paper fixes no count.
  double ransac_confidence = 0.999;
  std::uint32_t ransac_seed = 0x9e3779b9U;  ///< fixed seed: same input, same labels
  int plane_refinement_iterations = 10;     ///< most Eq. 7 refits while the inliers still change
  double gpf_lpr_fraction = 0.05;           ///< GPF: share of lowest points averaged as the LPR
  double gpf_seed_threshold = 0.10;         ///< GPF: seeds lie below LPR height + this [m]
  int gpf_iterations = 3;                   ///< GPF: refits of the seed plane on its inliers
  int plane_max_samples = 20000;            ///< points used for the initial fit (fixed stride)
  SeedRule seed_rule = SeedRule::kBand;
  double seed_band = 0.5;  ///< [m] width of the xy band for SeedRule::kBand
  /// [m] largest |delta_i - delta_j| across one link of Eq. 18 (iii); 0 = no limit, the
  /// paper's reading. A flat top less than r_g above the floor is joined by near-vertical
  /// links from the floor at its foot to its rim; a step limit cuts exactly those.
  double max_step = 0.0;
  double kappa_noise = 0.25;  ///< rejected ground above this kappa becomes noise
  /// [m] the halo (HaloSurfaceRefinement): base ground that fails Eq. 14 or 16 is estimated
  /// again from the neighbours with |delta_j - delta_i| <= halo_tolerance; 0 = off (paper).
  double halo_tolerance = 0.0;
  /// [m] ... when no point of another surface lies within this distance along the plane.
  double halo_clearance = 0.01;
  /// [m] 0 = the paper: the region is the seed's component (Eqs. 17-19). > 0: the region is
  /// every component of the Eq. 18 graph with min_component_points whose mean delta lies
  /// within component_band of the lowest large one's (the floor, not a raised top)
  /// (PlaneComponents); the seed's component alone when none does.
  double component_band = 0.0;
  int min_component_points = 100;  ///< smallest component accepted under component_band
  /// [m] 0 = the band holds on both sides of the reference. > 0: a component whose mean
  /// delta lies up to this far below the reference is ground too. Things stand on the
  /// floor, so nothing lower than it is a raised top: it is floor that lies lower there (a
  /// sand aisle 1 cm and a soil bed 2 cm below a concrete corridor, a floor dipping away).
  double component_depth = 0.0;
  /// [m^2] 0 = components are sized by their points. > 0 (organized path): by the surface
  /// they cover (each point's pixel footprint on the plane), so that a patch of floor at
  /// 3 m, a tenth as dense as one at 1 m, counts as much as the same patch near the robot.
  double min_component_area = 0.0;
  /// 0 = the paper: |N_i| >= n_neighbors at every depth (Sec. 3.2.1). > 0 (organized path):
  /// |N_i| >= min(n_neighbors, max(n_neighbors / 2, density_fill E_i)), E_i = pi r^2 / (the
  /// pixel footprint at p_i on the plane): the samples a sphere of r can hold there
  /// (neededNeighbours). A D435's floor at 2.7-3 m can hold about 23-35, too few for 30 once
  /// holes and depth noise take their share.
  double density_fill = 0.0;
  /// [m] 0 = the paper. > 0 (organized path): an Eq. 18 link across a gap in the image is
  /// refused when the pixels between hold a point more than gap_height above both ends: the
  /// floor of a bowl is within r_g of the table outside, across its wall.
  double gap_height = 0.0;
  /// 0 = the paper: rho_i >= rho_min everywhere (Eq. 14). > 0: a point more than
  /// raised_height above the plane with kappa_i > raised_kappa needs rho_i >= raised_rho_min
  /// (RaisedRule). On the floor the normal tilts with the noise, or with the sensor's
  /// distortion where the floor stays flat; on a hose lying on it, with its curved shape.
  double raised_rho_min = 0.0;
  double raised_height = 0.01;  ///< [m] where raised_rho_min starts to hold
  double raised_kappa = 0.03;   ///< ... for points curved more than this
  SearchMethod search = SearchMethod::kAuto;
  /// [pixels] search = box: base ground that has, within this many pixels (a square), a
  /// point on the other side of Eqs. 14 / 16 (a candidate beside an obstacle or a rejected
  /// point, or the reverse) takes a finer sphere — its own sampled one if it took its cell's
  /// box, the exact one if it took a sampled sphere — and so on from every point whose
  /// label a sphere turns (GreenSegPipeline). 0 = off.
  int box_boundary = 1;
  /// search = box: the rounds of the box_boundary pass. The first takes the points beside
  /// every label change, each next one the neighbours of the points whose label a sphere
  /// turned. 8 keeps the labels closest to the exact path's; 4 gives the same missed
  /// obstacles on the greenhouse trials and the learn frames with a higher mean IoU, but
  /// fewer frames at the agreement bar, and is hardly faster (0-4 ms a greenhouse frame;
  /// docs/box.md, "Fewer rounds").
  int box_passes = 8;
  /// search = box: of those rounds, the first this many also put in question the ground
  /// beside a point a sphere rejected; the later ones go on only from the points a sphere
  /// turned to ground (their rejected neighbours take a finer sphere). 8 (with box_passes
  /// 8): every round both ways. -realtime takes 2: with the decimation boundary test, the
  /// later rejections cost the trials' mean IoU (turn 0.510 against 0.530) while the ground
  /// they give back keeps the learn frames' (0.913 against 0.909 with 2 rounds in all).
  int box_reject_passes = 8;
  /// [pixels] S: organized clouds run Eqs. 3-21 (plane and verification) on a lattice of
  /// every S-th pixel in both directions (a 640x480 frame on 320x240 for S = 2), whose
  /// labels every base ground pixel then takes from its nearest base ground sample
  /// (LabelUpsampler); Eqs. 1, 2 and 6 stay on every pixel, n_neighbors and
  /// min_component_points are divided by S^2 on the lattice. 1 = off (every pixel; the
  /// labels of the path `search` names). docs/decimation.md.
  int decimation = 1;
  /// [lattice rows] decimation > 1: rejected base ground whose disk (the sphere of Eq. 10 on
  /// a plane parallel to the ground) spans fewer lattice rows than this takes its sphere on
  /// every pixel instead (FullResolutionSphereRefinement): the far floor at a grazing angle,
  /// which a lattice sphere of one or two rows rejects. 0 = off. docs/decimation.md.
  int decimation_rows = 4;
  /// decimation > 1: 1 = a base ground pixel (not a sample) that would take a ground
  /// sample's label while one of the 2 x 2 samples around it, within 2 r of it, is neither
  /// ground nor missing decides on its own Eq. 10 sphere on every pixel instead
  /// (LabelUpsampler::BoundaryTest): stems and edges one or two pixels wide, which no sample
  /// sees. Fewer missed obstacles on the greenhouse, 1.0-2.1 ms more a 640x480 frame, 6-10 ms
  /// more a greenhouse one before the 2 r (bench), 2-3 ms less since. 2 = that, then one ring
  /// at full resolution (BoundaryTest::ring): every ground pixel, not a sample and not tested,
  /// beside base ground the transfer rejected decides on its own sphere too: the foot of a
  /// stem whose samples all lie on the floor. On the greenhouse trials missed obstacles
  /// within 0.04 points of the exact path (with 1: within 0.19), 2.5-3 ms more a greenhouse
  /// frame.
  /// 0 = off.
  int decimation_boundary = 0;
  /// Threads for the organized neighbourhood work of one frame (0 = one per hardware
  /// thread). The labels do not depend on it.
  int frame_threads = 1;
};

/// Named parameter sets: the paper's Table 2 and Eqs. 17-21 exactly, or this project's best.
enum class Profile {
  kPaper,  ///< GreenSegParameters() as it is: Table 2, the seed's component, no halo stage
  kField,  ///< max_step, halo_tolerance and component_band on (README "Profiles")
};

/// The parameters of a profile (everything else as GreenSegParameters()).
GreenSegParameters profileParameters(Profile profile);

/// The real-time path (issue 18, README "Real time"): `p` with search = box, decimation 2,
/// decimation_boundary 2 and box_reject_passes 2, everything else as it was. The combination that
/// holds the truth bars against the exact organized path on the 45 mOSD learn frames and
/// the 4 x 4 greenhouse trials (mean IoU within 0.005, missed obstacles at most 0.2 points
/// above it; on the trials within 0.04) at 2.3 / 9.5 ms a 320x240 / 640x480 frame (bench,
/// one core); its labels are not the exact path's (52 of 56 real frames at the agreement bar).
GreenSegParameters realTimeParameters(GreenSegParameters p);

/// Checks ranges and consistency; returns an empty string when valid, otherwise one line
/// naming the offending parameter.
std::string validate(const GreenSegParameters& parameters);

std::string toString(PlaneMethod method);
std::string toString(HeightReference reference);
std::string toString(DistanceReference reference);
std::string toString(SeedRule rule);
std::string toString(SearchMethod method);
std::string toString(Profile profile);
bool fromString(const std::string& text, PlaneMethod& out);
bool fromString(const std::string& text, HeightReference& out);
bool fromString(const std::string& text, DistanceReference& out);
bool fromString(const std::string& text, SeedRule& out);
bool fromString(const std::string& text, SearchMethod& out);
bool fromString(const std::string& text, Profile& out);

}  // namespace pcl_greenseg
