# features: local normals and curvature from the radius neighbourhood (Eqs. 10-12, 15): the
# k-d tree reference, the organized fast path with its sphere tile grid and neighbourhood
# brackets, the lattice and voxel approximations (with the voxels' centroid grid) and the halo refinement.
target_sources(pcl_greenseg PRIVATE
  centroid_grid.cpp
  full_resolution_sphere_refinement.cpp
  halo_surface_refinement.cpp
  lattice_local_surface_estimation.cpp
  box_local_surface_estimation.cpp
  local_surface_estimation.cpp
  neighbourhood_bracket.cpp
  organized_local_surface_estimation.cpp
  organized_projection.cpp
  sphere_row_moments.cpp
  sphere_tile_grid.cpp
  voxel_local_surface_estimation.cpp
)
