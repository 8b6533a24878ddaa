// Order statistics of per-scan stage timings (median, p99) for reports. Pure functions.
#ifndef SAVIOUR_SLAM_TIMING_STATS_H_
#define SAVIOUR_SLAM_TIMING_STATS_H_

#include <string>
#include <vector>

#include "saviour/slam/segment_slam.h"

namespace saviour::slam {

// Returns the q-quantile (0..1, nearest rank) of `values`; 0 if empty.
double Quantile(std::vector<double> values, double q);

// A table "stage median_ms p99_ms max_ms" over `timings`, one line per stage.
std::string FormatTimingTable(const std::vector<StageTimings>& timings);

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_TIMING_STATS_H_
