# mapping: occupancy grids and the rolling costmap built from labelled clouds, and their
# map_server YAML + PGM files.
target_sources(pcl_greenseg PRIVATE
  map_server_io.cpp
  occupancy_grid.cpp
  occupancy_grid_builder.cpp
  rolling_costmap.cpp
)
