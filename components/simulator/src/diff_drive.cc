#include "saviour/simulator/diff_drive.h"

#include <algorithm>
#include <cmath>

namespace saviour::simulator {

namespace {

double Approach(double current, double target, double max_change) {
  return current + std::clamp(target - current, -max_change, max_change);
}

double ClearanceAt(const Vec2& p, double search_m, const SegmentIndex& index,
                   const std::vector<Circle>& others) {
  double clearance = index.Clearance(p, search_m);
  for (const Circle& other : others) {
    clearance = std::min(clearance, (other.center - p).norm() - other.radius_m);
  }
  return clearance;
}

}  // namespace

WheelMotion StepDiffDrive(const DriveLimits& limits, const VelocityCommand& command, double dt_s,
                          const SegmentIndex& index, const std::vector<Circle>& others,
                          DriveState* state) {
  const double v_target =
      std::clamp(command.linear_mps, -limits.max_linear_mps, limits.max_linear_mps);
  const double w_target =
      std::clamp(command.angular_radps, -limits.max_angular_radps, limits.max_angular_radps);
  const double v = Approach(state->linear_mps, v_target, limits.max_linear_accel_mps2 * dt_s);
  const double w = Approach(state->angular_radps, w_target, limits.max_angular_accel_radps2 * dt_s);

  const Pose2& p = state->pose;
  const double dyaw = w * dt_s;
  Pose2 next = p;
  if (std::abs(dyaw) < 1e-9) {
    next.x_m += v * dt_s * std::cos(p.yaw_rad);
    next.y_m += v * dt_s * std::sin(p.yaw_rad);
  } else {
    const double r = v / w;
    next.x_m += r * (std::sin(p.yaw_rad + dyaw) - std::sin(p.yaw_rad));
    next.y_m -= r * (std::cos(p.yaw_rad + dyaw) - std::cos(p.yaw_rad));
  }
  next.yaw_rad = NormalizeAngle(p.yaw_rad + dyaw);

  WheelMotion wheels{v * dt_s, dyaw, false};
  const double r = limits.radius_m;
  const double search = r + 0.5;
  const double before = ClearanceAt(p.position(), search, index, others);
  const double after = ClearanceAt(next.position(), search, index, others);
  // A move that ends inside the footprint is refused unless it backs away (so a robot in
  // contact can always leave); turning in place never changes a disc's clearance.
  if (after < r && after < before - 1e-12) {
    wheels.blocked = true;
    if (!state->in_contact) {
      ++state->collisions;
    }
    state->in_contact = true;
    state->linear_mps = 0;
    state->angular_radps = 0;
    state->pose.yaw_rad = next.yaw_rad;
    return wheels;
  }
  state->pose = next;
  state->linear_mps = v;
  state->angular_radps = w;
  // Hysteresis: the contact ends once the robot is clearly free again.
  if (state->in_contact && after > r + 0.02) {
    state->in_contact = false;
  }
  return wheels;
}

}  // namespace saviour::simulator
