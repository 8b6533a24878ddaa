// The merged map as pictures: an occupancy grid in nav_msgs/OccupancyGrid's conventions
// (row-major from the origin cell, -1 unknown, 0 free, 100 occupied), a PNG of it, and an SVG
// of the merged segments in each robot's colour.
//
// Free space comes from what the robots saw through: each view's triangles between the robot
// and the end points of the segments it saw (map_merger.h), and a disc around every pose of
// the robots' trajectories. Unknown cells inside the map's extent are the uncleared area.
// Pure functions; thread-compatible.
#ifndef SAVIOUR_COMSTATION_MAP_RASTER_H_
#define SAVIOUR_COMSTATION_MAP_RASTER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "saviour/comstation/geometry.h"
#include "saviour/comstation/map_merger.h"

namespace saviour::comstation {

struct OccupancyGrid {
  double resolution_m = 0.1;
  Vec2 origin = Vec2::Zero();  // map-frame position of cell (0, 0)'s corner
  int width = 0, height = 0;
  std::vector<int8_t> data;  // width * height, row y * width + x

  int8_t At(int x, int y) const { return data[static_cast<size_t>(y) * width + x]; }
  // Counts of cells by value.
  size_t Count(int8_t value) const;
};

struct RasterOptions {
  double resolution_m = 0.1;
  double margin_m = 1.0;             // around the map's extent
  double trajectory_radius_m = 0.4;  // free disc around each trajectory pose
  double max_view_range_m = 8.0;     // a view's triangles farther than this are not free
  int max_cells = 4000 * 4000;       // a bigger extent is refused (bad input guard)
};

struct RasterInput {
  std::vector<MergedSegment> segments;
  std::vector<View> views;
  std::vector<Vec2> trajectory_points;
};

// Rasterises; an empty input gives an empty grid (width 0).
OccupancyGrid Rasterise(const RasterInput& input, const RasterOptions& options = {});

// PNG bytes: occupied black, free white, unknown grey; y up (row 0 at the bottom).
std::vector<uint8_t> GridToPng(const OccupancyGrid& grid);
// PNG bytes with the uncleared area as transparent and free as a light wash, for overlaying
// the live map in the browser.
std::vector<uint8_t> GridToOverlayPng(const OccupancyGrid& grid);

// The colour of robot i, as "#rrggbb" (the same palette as the web page).
std::string RobotColour(int index);

// SVG of the merged map (1 px = 1 cm... scaled by `pixels_per_m`), segments in their
// first robot's colour, optional robot poses and victims as labelled marks.
struct SvgMark {
  Vec2 position;
  std::string label;
  std::string colour;
};
std::string MapToSvg(const std::vector<MergedSegment>& segments, const std::vector<SvgMark>& marks,
                     double pixels_per_m = 40.0);

}  // namespace saviour::comstation

#endif  // SAVIOUR_COMSTATION_MAP_RASTER_H_
