# pcl_greenseg_simulate scene (docs/simulator.md). Lengths in metres, angles in degrees.

# ---- layout (paper Sec. 3.1.1)
greenhouse: true  # build the greenhouse; false: floor and extra_boxes only
layout_seed: 1  # seed of the geometry (plants, residue, roughness)
corridor_width: 2.0  # [m] central concrete corridor
aisle_width: 1.0  # [m] free floor between two crop rows
row_width: 1.0  # [m] foliage band of a row
aisles_per_side: 11  # lateral aisles on each side
north_length: 12.5  # [m] aisle length north (+y)
south_length: 22.5  # [m] aisle length south (-y)
headland: 0.6  # [m] corridor edge to first plant
plant_height: 2.0  # [m] tomato plants
plant_spacing: 0.5  # [m] along a row
foliage_bottom: 0.3  # [m] lowest leaf clusters
foliage_porosity: 0.35  # share of rays passing a leaf cluster
leaf_overhang: 0.15  # [m] leaves over the aisle edge
stem_radius: 0.012  # [m]
post_spacing: 4.0  # [m] steel posts along rows and row heads
post_radius: 0.04  # [m]
post_height: 3.5  # [m]
arc_spacing: 4.0  # [m] roof arcs along the corridor
arc_eave: 3.5  # [m] roof arc height at its ends
arc_ridge: 4.5  # [m] roof arc height at its top
cable_height: 2.4  # [m] crop-support cables above the rows
hose_radius: 0.0125  # [m] irrigation hoses along the rows
pipe_radius: 0.025  # [m] heating pipes at the row heads
pipe_height: 0.15  # [m] heating pipe axis above the floor
residue_density: 0.15  # harvest residue items per m^2 of aisle

# ---- terrain
slope_x: 0.005  # dz/dx along the corridor
slope_y: 0.01  # dz/dy (1 % northern gradient)
terrain_cell: 0.02  # [m] height-field resolution
floor_material: concrete  # corridor and everything outside the rows
aisle_materials: [sand, gravel, soil]  # materials of the aisles, cycled

# ---- materials
concrete_roughness: 0.001  # [m] peak height noise
concrete_wavelength: 0.5  # [m] height noise lattice
concrete_offset: 0.0  # [m] level against the base plane
concrete_dropout: 0.0  # share of invalid pixels
sand_roughness: 0.006  # [m] peak height noise
sand_wavelength: 0.25  # [m] height noise lattice
sand_offset: -0.01  # [m] level against the base plane
sand_dropout: 0.0  # share of invalid pixels
gravel_roughness: 0.012  # [m] peak height noise
gravel_wavelength: 0.04  # [m] height noise lattice
gravel_offset: 0.0  # [m] level against the base plane
gravel_dropout: 0.02  # share of invalid pixels
soil_roughness: 0.03  # [m] peak height noise
soil_wavelength: 0.35  # [m] height noise lattice
soil_offset: -0.02  # [m] level against the base plane
soil_dropout: 0.05  # share of invalid pixels

# ---- element classes
post_truth: auto  # ground | obstacle | auto (by height)
post_dropout: 0.15  # share of invalid pixels
stem_truth: auto  # ground | obstacle | auto (by height)
stem_dropout: 0.0  # share of invalid pixels
foliage_truth: auto  # ground | obstacle | auto (by height)
foliage_dropout: 0.02  # share of invalid pixels
hose_truth: obstacle  # ground | obstacle | auto (by height)
hose_dropout: 0.4  # share of invalid pixels
residue_truth: ground  # ground | obstacle | auto (by height)
residue_dropout: 0.1  # share of invalid pixels
heating_pipe_truth: auto  # ground | obstacle | auto (by height)
heating_pipe_dropout: 0.25  # share of invalid pixels
roof_arc_truth: auto  # ground | obstacle | auto (by height)
roof_arc_dropout: 0.0  # share of invalid pixels
cable_truth: auto  # ground | obstacle | auto (by height)
cable_dropout: 0.0  # share of invalid pixels
box_truth: auto  # ground | obstacle | auto (by height)
box_dropout: 0.0  # share of invalid pixels
extra_boxes: []  # x0 y0 z0 x1 y1 z1 per box (z above the base plane)
robot_height: 0.5  # [m] H_robot: obstacle / above boundary

# ---- sensor (D435)
mount: [0.4, 0.0, 0.5, 0.0, 30.0, 0.0]  # camera in base_link: x y z [m] roll pitch yaw [deg]
min_range: 0.2  # [m] nearest valid depth
max_range: 10.0  # [m] farthest valid depth
depth_noise: true  # sigma(z) = z^2 subpixel / (f baseline)
subpixel: 0.08  # [px] stereo subpixel error
baseline: 0.05  # [m] stereo baseline
stereo_shadow: true  # invalid band left of foreground edges
edge_jump: 0.05  # relative depth jump of an edge pixel
edge_dropout: 0.3  # share of edge pixels lost

# ---- artefacts
artefacts: true  # ghosts, glare and flying pixels
flying_rate: 0.5  # share of edge pixels flying at full backlight
ghost_patches: 3.0  # multipath patches per frame at sin(el) = 1
ghost_density: 0.5  # share of floor pixels of a patch
ghost_depth_min: 0.05  # [m] ghosts below the floor, least
ghost_depth_max: 0.5  # [m] ghosts below the floor, most
saturation_patches: 2.0  # blind spots per frame at sin(el) = 1
flare_patches: 3.0  # flare patches per frame at cos(el) = 1, facing sun
flare_lost: 0.6  # share of flare pixels lost
flare_corrupt: 0.3  # share of flare pixels with a wrong depth

# ---- motion
roll_amplitude: 0.8  # [deg] wheel-level roll noise
pitch_amplitude: 0.8  # [deg] wheel-level pitch noise
corridor_speed: 1.0  # [m/s] along the central corridor
row_speed: 0.5  # [m/s] between the rows
turn_rate: 30.0  # [deg/s] rotation in place
