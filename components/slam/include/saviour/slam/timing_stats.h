// Order statistics of per-scan stage timings (median, p99) for reports. Pure functions.
#ifndef SAVIOUR_SLAM_TIMING_STATS_H_
#define SAVIOUR_SLAM_TIMING_STATS_H_

#include <string>
#include <vector>

#include "saviour/slam/segment_slam.h"

namespace saviour::slam {

// Returns the q-quantile (0..1, nearest rank) of `values`; 0 if empty.
double Quantile(std::vector<double> values, double q);

// Each scan's total with the loop closure amortised: its own time without the loop closure
// stage plus that stage's mean over all scans (closures are searched every few keyframes and
// the graph optimised every few dozen, so their cost falls on few scans).
std::vector<double> AmortisedTotals(const std::vector<StageTimings>& timings);

// A table "stage median_ms p99_ms max_ms" over `timings`, one line per stage and one for
// AmortisedTotals.
std::string FormatTimingTable(const std::vector<StageTimings>& timings);

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_TIMING_STATS_H_
