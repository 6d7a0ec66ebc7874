# Nominal mOSD mount: camera optical frame -> base_link, p_base = R p_cam + t, row-major [R|t].
# The camera sits 0.59 m above the floor, pitched 38.5 degrees down; the same as
#   x: 0, y: 0, z: 0.59, roll: 0, pitch: 38.5, yaw: 0
# Per-frame calibrated mounts are in mosd_learn/extrinsics_calibrated.txt.
matrix: [0, -0.622515, 0.782608, 0,
         -1, 0, 0, 0,
         0, -0.782608, -0.622515, 0.59]
