// The hard safety layer: whatever the forces say, the robot never drives into what its laser
// sees. A speed is allowed only if the disc (plus a margin) stays clear of every return along
// the arc it sweeps while braking from it — the arc of the commanded turn, not just the
// straight corridor ahead; turning in place is always allowed. Pure.
#ifndef SAVIOUR_NAVIGATION_SAFETY_H_
#define SAVIOUR_NAVIGATION_SAFETY_H_

#include <vector>

#include "saviour/navigation/types.h"

namespace saviour::navigation {

struct SafetyOptions {
  double robot_radius_m = 0.3;
  double margin_m = 0.08;                  // kept free around the robot's disc
  double deceleration_mps2 = 1.0;          // the base's braking (and acceleration)
  double angular_acceleration_rps2 = 4.0;  // the base's
  double reaction_time_s = 0.15;           // one scan period plus latency
  // How fast something that may move (a teammate running this same layer, unheard; a
  // person) may come closer: the robot's own top speed.
  double moving_obstacle_speed_mps = 0.6;
};

// Largest speed in [0, requested] (same sign) that, driving the arc of (requested,
// angular_rps), can stop before the disc touches any of `points` (the live scan, robot frame:
// x forward). A negative request (backing up) is limited the same way.
double LimitSpeed(double requested_mps, double angular_rps,
                  const std::vector<Vec2>& points_robot_frame, const SafetyOptions& options);

// LimitSpeed for returns of something that may itself move, from any side, at up to
// options.moving_obstacle_speed_mps, from when the scan was taken (`scan_age_s` ago) until
// the robot has stopped: the disc keeps that much more clearance at each point of its
// braking arc, the more the later it gets there. What comes in from beside the corridor is
// seen in time, not only what stands in it.
double LimitSpeedAmongMoving(double requested_mps, double angular_rps,
                             const std::vector<Vec2>& points_robot_frame,
                             const SafetyOptions& options, double scan_age_s);

}  // namespace saviour::navigation

#endif  // SAVIOUR_NAVIGATION_SAFETY_H_
