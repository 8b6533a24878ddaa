// ExplorableArea: the floor area a mission can explore, the denominator of "% explored". Pure.
#ifndef SAVIOUR_SIMULATOR_EXPLORABLE_AREA_H_
#define SAVIOUR_SIMULATOR_EXPLORABLE_AREA_H_

#include "saviour/simulator/world.h"

namespace saviour::simulator {

// The area to explore, as the simulator counts explored area: the coverage-grid cells (cell_m)
// a laser of range_max_m can sweep from the floor the robots can reach from the first start
// pose (cell centres joined by unobstructed moves to their 4 neighbours; closed doors block).
// An explorer that swept everything reads 100 %.
double ExplorableArea(const World& world, double cell_m, double range_max_m = 20.0);

}  // namespace saviour::simulator

#endif  // SAVIOUR_SIMULATOR_EXPLORABLE_AREA_H_
