# GreenSeg ground segmentation parameters (pcl_greenseg). Keys are the
# GreenSegParameters field names; a file may set any subset of them, and keys it
# leaves out keep their defaults.

# ---- Table 2 of the paper ----
max_surface_height: 0.12            # h_ground [m]: plane tolerance (Eqs. 6, 18)
max_incline: 30.0                   # theta_max [deg]: horizontal prior (Eqs. 4, 6)
robot_height: 0.5                   # H_robot [m]: obstacle / above boundary (Eq. 6)
n_neighbors: 30                     # minimum |N_i| for a local normal (Sec. 3.2.1)
r_neighbors: 0.05                   # r [m]: neighbourhood radius (Eq. 10)
rho_min: 0.9                        # rho_min: normal consistency threshold (Eq. 14)
kappa_max: 0.05                     # kappa_max: curvature threshold (Eq. 16)
r_growing: 0.05                     # r_g [m]: region-growing adjacency (Eq. 18)
max_distance_filtered: 3.0          # [m] farthest distance kept (see distance_reference)
min_distance_filtered: 0.3          # [m] nearest distance kept (see distance_reference)

# ---- Eq. 2 ----
radial_min_distance: 0.3            # d_min [m] on sqrt(x^2 + y^2) in base_link

# ---- implementation choices ----
distance_reference: camera_depth    # camera_depth | range: distance measured by min/max_distance_filtered
plane_method: ransac                # ransac | gpf: how the global ground plane is found
height_reference: plane             # plane | base_link: Eq. 6's z: distance to the plane, or base_link z
ransac_iterations: 500              # RANSAC hypotheses at most
ransac_confidence: 0.999            # stop once an all-ground sample is this likely (1 = every hypothesis)
ransac_seed: 0x9e3779b9             # fixed RANSAC seed: same input, same labels
plane_refinement_iterations: 10     # most Eq. 7 refits while the inlier set still changes
gpf_iterations: 3                   # GPF: refits of the seed plane on its inliers
gpf_lpr_fraction: 0.05              # GPF: share of lowest points averaged as the LPR
gpf_seed_threshold: 0.1             # GPF [m]: seeds lie below LPR height + this
plane_max_samples: 20000            # points used for the initial plane fit (fixed stride)
seed_rule: band                     # closest | band: region-growing seed (Eq. 17)
seed_band: 0.5                      # [m] width of the xy band for seed_rule band
max_step: 0.0                       # [m] largest |delta_i - delta_j| of one Eq. 18 link; 0 = no limit
kappa_noise: 0.25                   # rejected ground above this kappa becomes noise
halo_tolerance: 0.0                 # [m] rejected ground re-estimated from its own surface (|delta_j - delta_i| <= this); 0 = off
halo_clearance: 0.01                # [m] ... unless another surface lies this close along the plane
component_band: 0.0                 # [m] accept every Eq. 18 component whose mean delta is this close to the lowest large one's; 0 = the seed's only
component_depth: 0.0                # [m] ... and every one whose mean delta lies up to this far below it; 0 = the band on both sides
gap_height: 0.0                     # [m] organized: no Eq. 18 link across a gap that holds a point this far above both ends; 0 = off
raised_rho_min: 0.0                 # a point more than raised_height above the plane, kappa above raised_kappa, needs rho >= this (Eq. 14); 0 = off
raised_height: 0.01                 # [m] ... where raised_rho_min starts to hold
raised_kappa: 0.03                  # ... for points whose kappa exceeds this
min_component_points: 100           # smallest component accepted under component_band
min_component_area: 0.0             # [m^2] organized: size components by the floor they cover, not their points; 0 = points
density_fill: 0.0                   # organized: |N_i| needs min(n_neighbors, this share of the samples a sphere of r holds at p_i's depth and angle); 0 = n_neighbors everywhere
search: auto                        # auto | organized | kdtree | lattice | box | voxel: neighbours for Eqs. 10-19: image grid (organized, exact), its lattice or depth-gated boxes (real time), kd-tree (the reference) or 1 cm voxels (fast, any cloud)
box_boundary: 1                     # [pixels] search = box: points this near a label change take a finer sphere (boxed: sampled, sampled: exact); 0 = off
box_passes: 8                       # search = box: rounds of the box_boundary pass (each takes the neighbours of the points the last one turned); 8 = closest to the exact labels, 4 = same missed obstacles, higher mean IoU
box_reject_passes: 8                # search = box: of those rounds, how many also put in question the ground beside a point a sphere rejected (later ones only the rejected points beside new ground); 2 in -realtime
decimation: 1                       # [pixels] organized clouds: Eqs. 3-21 on every S-th pixel (1, 2 and 6 on all), labels carried to the rest by the nearest sample; 1 = every pixel
decimation_rows: 4                  # [lattice rows] decimation > 1: rejected base ground whose disk spans fewer lattice rows takes its sphere on every pixel (the far floor); 0 = off
decimation_boundary: 0              # decimation > 1: 1 = a pixel beside a sample that is not ground decides on its own sphere (thin stems; fewer missed obstacles, slower); 2 = also the ground pixels beside rejected ground (one ring, fewer still); 0 = off
frame_threads: 1                    # threads for the organized neighbourhoods of one frame (0 = all; same labels)
