#pragma once

#include <string>

#include "pcl_greenseg/mapping/occupancy_grid.h"

namespace pcl_greenseg {

/// The map_server YAML of `grid` whose image is `image_name` (relative to the YAML): trinary
/// mode, origin [origin_x, origin_y, 0], negate 0, occupied_thresh 0.65, free_thresh 0.196
/// (map_saver's values: the unknown grey 205 is 0.196 occupied, just above free_thresh).
/// Numbers in their shortest exact form, so that a load and a save give the same bytes.
std::string formatMapServerYaml(const OccupancyGrid& grid, const std::string& image_name);

/// The binary PGM (P5) map_saver writes: occupied 0, free 254, unknown 205; the first image
/// row is the grid's last (highest y), as map_server reads it.
std::string formatMapServerPgm(const OccupancyGrid& grid);

/// Writes `yaml_path` and the PGM beside it (same name, extension .pgm), each through a
/// temporary file and rename. `yaml_path` must end in .yaml. One-line `error` on failure.
bool saveMapServer(const std::string& yaml_path, const OccupancyGrid& grid, std::string& error);

/// Reads a map_server map: the YAML (image, resolution, origin, negate, occupied_thresh,
/// free_thresh, mode trinary or absent) and its binary PGM (P5, maxval 255). A cell is
/// occupied when its occupancy (1 - value / 255, or value / 255 when negated) exceeds
/// occupied_thresh, free when below free_thresh, unknown otherwise. Refused with one line:
/// missing files or keys, a rotated origin (yaw != 0), other modes, malformed PGM, sizes over
/// kMaxGridCells.
bool loadMapServer(const std::string& yaml_path, OccupancyGrid& grid, std::string& error);

/// A colour picture of the grid, oriented like the PGM: free in the ground colour, occupied
/// in the obstacle colour, unknown grey; written through a temporary file and rename.
bool saveGridPreviewPng(const std::string& png_path, const OccupancyGrid& grid, std::string& error);

}  // namespace pcl_greenseg
