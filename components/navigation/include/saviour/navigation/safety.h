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
};

// Largest speed in [0, requested] (same sign) that, driving the arc of (requested,
// angular_rps), can stop before the disc touches any of `points` (the live scan, robot frame:
// x forward). A negative request (backing up) is limited the same way.
double LimitSpeed(double requested_mps, double angular_rps,
                  const std::vector<Vec2>& points_robot_frame, const SafetyOptions& options);

// For returns of something that may be closing in as fast as the robot (a teammate running
// this same layer, unheard): both brake, so the robot keeps twice its braking distance from
// them. LimitSpeed with these options allows exactly that.
SafetyOptions ForMovingObstacles(const SafetyOptions& options);

}  // namespace saviour::navigation

#endif  // SAVIOUR_NAVIGATION_SAFETY_H_
