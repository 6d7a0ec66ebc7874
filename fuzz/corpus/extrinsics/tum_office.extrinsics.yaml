# Camera -> base_link of the TUM office frame, estimated from its floor (levelled on the
# dominant plane within max_incline): 1.732 m above the floor, pitched 27.7 deg down.
matrix: [0.006730, -0.465401, 0.885074, 0.0,
         -0.999895, -0.014459, 0.0, 0.0,
         0.012797, -0.884982, -0.465449, 1.732106]
