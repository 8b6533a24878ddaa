// `saviour bag convert --carmen`: a CARMEN laser log (FLASER lines) as an MCAP recording of
// /<robot>/scan (sensor_msgs/LaserScan) and /<robot>/odom (nav_msgs/Odometry, from the log's
// odometry pose), stamped and timed with the log's timestamps, so the shared SLAM logs replay
// into the live SLAM node as `saviour slam run --carmen` reads them. A pure function.
#ifndef SAVIOUR_BAG_NODE_CARMEN_CONVERT_H_
#define SAVIOUR_BAG_NODE_CARMEN_CONVERT_H_

#include <cstdint>
#include <string>

#include "saviour/bag/mcap.h"

namespace saviour::bag {

struct CarmenConvertOptions {
  std::string input;   // .clf
  std::string output;  // .mcap
  std::string robot = "robot1";
  int domain = 0;             // recorded as the channels' domain_id
  double max_range_m = 49.9;  // LaserScan.range_max (as saviour slam run reads the logs)
  WriterOptions writer;
};

struct CarmenConvertStats {
  int scans = 0;
  int skipped_lines = 0;
};

// Fails if the input cannot be read or holds no scan; malformed lines are counted and skipped.
Result<CarmenConvertStats> ConvertCarmen(const CarmenConvertOptions& options);

// The log's time in ns, as the converter stamps it (rounded to the nearest ns).
uint64_t CarmenTimeNs(double time_s);

}  // namespace saviour::bag

#endif  // SAVIOUR_BAG_NODE_CARMEN_CONVERT_H_
