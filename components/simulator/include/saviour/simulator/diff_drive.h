// Differential-drive kinematics with Pioneer P2AT-like limits and collision: a robot is a disc;
// a step that would bring it closer to a wall or another robot than its radius does not
// translate it (it may still turn), its velocities drop to zero, and a new contact is counted. Pure
// functions on plain state; thread-compatible.
#ifndef SAVIOUR_SIMULATOR_DIFF_DRIVE_H_
#define SAVIOUR_SIMULATOR_DIFF_DRIVE_H_

#include <cstdint>
#include <vector>

#include "saviour/simulator/geometry.h"
#include "saviour/simulator/segment_index.h"

namespace saviour::simulator {

struct DriveLimits {
  double max_linear_mps = 0.7;
  double max_angular_radps = 2.0;
  double max_linear_accel_mps2 = 1.0;
  double max_angular_accel_radps2 = 4.0;
  double radius_m = 0.3;  // footprint for collisions (a P2AT is 0.63 x 0.50 m)
};

struct VelocityCommand {
  double linear_mps = 0;
  double angular_radps = 0;
};

struct DriveState {
  Pose2 pose;
  double linear_mps = 0;
  double angular_radps = 0;
  uint32_t collisions = 0;  // contact events since start
  bool in_contact = false;  // touching now; a contact is counted once until it ends
};

// What the wheels did in one step, in the robot's frame: what odometry senses. When a
// collision blocks the robot, the wheels still turned (they slip against the obstacle).
struct WheelMotion {
  double forward_m = 0;
  double yaw_rad = 0;
  bool blocked = false;
};

// Advances `state` by dt_s towards `command` (clamped to the limits, accelerations limited),
// integrating the arc exactly. `others` are the other robots.
WheelMotion StepDiffDrive(const DriveLimits& limits, const VelocityCommand& command, double dt_s,
                          const SegmentIndex& index, const std::vector<Circle>& others,
                          DriveState* state);

}  // namespace saviour::simulator

#endif  // SAVIOUR_SIMULATOR_DIFF_DRIVE_H_
