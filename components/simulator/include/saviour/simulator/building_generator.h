// A seeded generator of large random office-like buildings for scale tests: a grid of
// corridors, each block between them split recursively into rooms, every wall with a door gap,
// victims in rooms and robot starts next to the station. Same options, same building.
// Pure function; thread-safe.
#ifndef SAVIOUR_SIMULATOR_BUILDING_GENERATOR_H_
#define SAVIOUR_SIMULATOR_BUILDING_GENERATOR_H_

#include <cstdint>

#include "saviour/simulator/world.h"

namespace saviour::simulator {

struct BuildingOptions {
  double width_m = 200;
  double height_m = 200;
  uint64_t seed = 1;
  double corridor_spacing_m = 25;  // centre to centre
  double corridor_width_m = 3;
  double min_room_m = 4;  // rooms are split until both sides are below max_room_m
  double max_room_m = 9;
  double door_width_m = 1.0;
  int victims = 40;
  int robot_starts = 16;
};

World GenerateBuilding(const BuildingOptions& options);

}  // namespace saviour::simulator

#endif  // SAVIOUR_SIMULATOR_BUILDING_GENERATOR_H_
