# Camera -> base_link of the NYU dining-room frame, estimated from its floor (levelled on the
# dominant plane within max_incline): 1.339 m above the floor, pitched 15.9 deg down.
matrix: [0.001463, -0.273345, 0.961915, 0.0,
         -0.999986, -0.005354, 0.0, 0.0,
         0.005150, -0.961901, -0.273349, 1.338746]
