// Local map consistency: how well a trajectory makes its own laser scans agree, with no
// reference trajectory. The scans are placed at the trajectory's poses and their returns fall
// into square cells, kept apart per window of `window_scans` consecutive scans, so that only
// scans close in time are compared (the scale of a relative pose error over that many
// scans). In each (cell, window) that at least `min_scans` scans hit and whose points spread
// along a line, the wall's thickness is the rms distance of the points from their best-fit
// line. A trajectory that puts the same wall at different offsets in nearby scans makes it
// thicker; the sensor's range noise is the floor.
//
// It answers a question relative errors against a reference cannot: whether the reference
// or the estimate agrees better with the data. Pure functions, thread-safe.
#ifndef SAVIOUR_SLAM_MAP_CONSISTENCY_H_
#define SAVIOUR_SLAM_MAP_CONSISTENCY_H_

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "saviour/slam/types.h"

namespace saviour::slam {

struct MapConsistencyOptions {
  double cell_m = 0.5;
  double min_range_m = 0.1;
  double max_range_m = 8.0;  // far returns are sparse and their angle error dominates
  int window_scans = 10;
  int min_scans = 4;
  // A cell counts only if its points spread at least this much (standard deviation) along
  // their line: a corner or a few points of clutter has no thickness to speak of.
  double min_spread_m = 0.12;
};

// (cell x, cell y, window) packed into one key.
using ConsistencyCell = uint64_t;

// Wall thickness (m) of every cell that qualifies. `poses[i]` is the pose of `scans[i]`
// (world_from_laser); both vectors must have the same length.
std::unordered_map<ConsistencyCell, double> WallThickness(const std::vector<LaserScan>& scans,
                                                          const std::vector<Pose2>& poses,
                                                          const MapConsistencyOptions& options);

struct ConsistencySummary {
  int cells = 0;
  double median_m = 0.0;
  double mean_m = 0.0;
};

// The thickness of several trajectories of the same scans, over the cells that all of them
// have, so that they are compared on the same walls. The trajectories must share a frame
// (AlignTrajectory). One summary per trajectory, in order.
std::vector<ConsistencySummary> CompareConsistency(
    const std::vector<LaserScan>& scans, const std::vector<std::vector<Pose2>>& trajectories,
    const MapConsistencyOptions& options);

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_MAP_CONSISTENCY_H_
