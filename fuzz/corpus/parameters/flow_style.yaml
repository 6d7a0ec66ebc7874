{max_surface_height: 0.12, max_incline: 30, seed_rule: closest, search: kdtree}
