// Streaming reader for CARMEN laser logs (FLASER lines) and a writer for TUM trajectories.
// Malformed lines are reported through a problem callback with their line number and skipped;
// the reader never throws and never stops early on bad input. Stateless functions; safe to
// call from several threads on different streams.
#ifndef SAVIOUR_SLAM_CARMEN_READER_H_
#define SAVIOUR_SLAM_CARMEN_READER_H_

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "saviour/slam/types.h"

namespace saviour::slam {

struct CarmenScan {
  LaserScan scan;
  Pose2 laser_pose;     // the x y theta fields
  Pose2 odometry_pose;  // the odom_x odom_y odom_theta fields
  double time_s = 0.0;  // the first timestamp after the odometry
  int line_number = 0;
};

struct CarmenReadOptions {
  // Ranges >= this are "no return" (the scan's max_range_m). The logs use their sensor's
  // maximum (50, 51.x, 81.91 m); anything from here up is treated as no return.
  double max_range_m = 49.9;
};

// Called with the 1-based line number and a message for every line that is skipped.
using CarmenProblemCallback = std::function<void(int line_number, const std::string& message)>;

struct CarmenReadStats {
  int lines = 0;
  int scans = 0;
  int skipped = 0;  // malformed FLASER lines
  int ignored = 0;  // comments, blank lines and other message types
};

// Reads every FLASER line of `in`, calling `on_scan` for each good one. Beam i points at
// -90 deg + i * res, res = 1 deg for 180/181 beams, 0.5 deg for 360/361, else 180/(n-1) deg.
CarmenReadStats ReadCarmen(std::istream& in, const CarmenReadOptions& options,
                           const std::function<void(const CarmenScan&)>& on_scan,
                           const CarmenProblemCallback& on_problem);

// Parses one FLASER line. Returns false and sets `error` if it is malformed.
[[nodiscard]] bool ParseFlaserLine(const std::string& line, const CarmenReadOptions& options,
                                   CarmenScan* out, std::string* error);

// Writes `t x y z qx qy qz qw` (z = 0, rotation about z) with fixed precision.
void WriteTumLine(std::ostream& out, double time_s, const Pose2& pose);

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_CARMEN_READER_H_
