// SlamNodeOptions: what the SLAM node needs besides the library's options, filled from node
// parameters (--params-file, -p name:=value). Parameter names are the node's own (below) or
// any SegmentSlamOptions name from saviour/slam/slam_option_names.h. Pure; thread-safe.
#ifndef SAVIOUR_SLAM_NODE_SLAM_NODE_OPTIONS_H_
#define SAVIOUR_SLAM_NODE_SLAM_NODE_OPTIONS_H_

#include <string>

#include "conversion.h"
#include "saviour/dds/node.h"
#include "saviour/slam/segment_slam.h"

namespace saviour::slam {

struct SlamNodeOptions {
  std::string robot_id = "robot1";  // topics live in /<robot_id>
  Pose2 map_from_odom;              // the robot's start pose in the map (--initial-pose)
  SegmentSlamOptions slam = CreateSegmentSlamOptions();
  ScanCheckOptions scan_check;  // expected_beams, max_nan_fraction
  // Periods in the scans' time: SegmentMap snapshot while the map changes (also after every
  // loop closure), Path and MarkerArray.
  double segment_map_period_s = 5.0;
  double trajectory_period_s = 1.0;
  double trajectory_min_spacing_m = 0.1;
  double warn_period_s = 5.0;  // at most one warning per problem kind per this (wall time)
  // A scan waits for odometry at its stamp until odometry this much newer than it would be
  // needed, or until max_pending_scans are waiting; then it is dropped (counted).
  double odometry_wait_s = 1.0;
  int max_pending_scans = 20;
  // A scan or odometry stamp this far before the newest one seen means time went back (a
  // simulator restart): the node starts a new map. Smaller steps back are out-of-order
  // samples and are dropped.
  double time_jump_s = 1.0;
  dds::NodeOptions node;  // name, namespace, domain, backend, QoS, sim time
};

// Starts from `defaults` and applies `parameters` (use_sim_time is the node's and skipped).
// An unknown name, a wrongly typed value or an out-of-range value is an error naming it.
Result<SlamNodeOptions> SlamNodeOptionsFromParameters(const dds::Parameters& parameters,
                                                      SlamNodeOptions defaults);

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_NODE_SLAM_NODE_OPTIONS_H_
