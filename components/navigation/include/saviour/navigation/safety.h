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
  double margin_m = 0.08;          // kept free around the robot's disc
  double deceleration_mps2 = 1.0;  // the base's braking
  double reaction_time_s = 0.15;   // one scan period plus latency
};

// Largest speed in [0, requested] (same sign) that, driving the arc of (requested,
// angular_rps), can stop before the disc touches any of `points` (the live scan, robot frame:
// x forward). A negative request (backing up) is limited the same way.
double LimitSpeed(double requested_mps, double angular_rps,
                  const std::vector<Vec2>& points_robot_frame, const SafetyOptions& options);

// Largest turn rate in [0, |angular_rps|] (same sign) at which a base now moving at
// `current_mps` keeps its disc clear of `points` while it brakes to a stop: it slows at
// deceleration_mps2 after reaction_time_s and turns all the while, so a sharp turn ordered
// with a lower speed sweeps a tighter curve than the arc LimitSpeed checked for that speed.
// 0 when no rate is clear.
double LimitTurnWhileBraking(double current_mps, double angular_rps,
                             const std::vector<Vec2>& points_robot_frame,
                             const SafetyOptions& options);

}  // namespace saviour::navigation

#endif  // SAVIOUR_NAVIGATION_SAFETY_H_
