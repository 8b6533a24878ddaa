#include "saviour/navigation/safety.h"

#include <cmath>

namespace saviour::navigation {

namespace {

constexpr double kStep = 0.01;  // m along the arc

// Where the robot's centre is after `distance` along the arc of curvature `curvature`
// (1/m, left positive), driving in direction `sign`.
Vec2 AlongArc(double distance, double curvature, double sign) {
  if (std::abs(curvature) < 1e-9) return Vec2(sign * distance, 0);
  const double angle = distance * curvature;
  return Vec2(sign * std::sin(angle) / curvature, (1 - std::cos(angle)) / curvature);
}

}  // namespace

double LimitSpeed(double requested_mps, double angular_rps,
                  const std::vector<Vec2>& points_robot_frame, const SafetyOptions& options) {
  if (requested_mps == 0) return 0;
  const double sign = requested_mps > 0 ? 1.0 : -1.0;
  const double speed = std::abs(requested_mps);
  const double clearance = options.robot_radius_m + options.margin_m;
  const double a = options.deceleration_mps2, t = options.reaction_time_s;
  const double needed = speed * t + speed * speed / (2 * a);
  const double curvature = std::isfinite(angular_rps) ? angular_rps / speed : 0.0;
  // How far along the arc the disc stays clear (up to what braking from `speed` needs).
  double free = needed + kStep;
  for (double s = kStep; s <= needed + kStep; s += kStep) {
    const Vec2 centre = AlongArc(s, curvature, sign);
    bool touches = false;
    for (const Vec2& point : points_robot_frame) {
      if (!point.allFinite()) continue;
      const double distance = (point - centre).norm();
      // Inside the clearance and closer than now: a point the robot is already next to only
      // blocks motion towards it, so it can always back or turn away.
      if (distance < clearance && distance < point.norm() - 1e-9) {
        touches = true;
        break;
      }
    }
    if (touches) {
      free = std::max(0.0, s - kStep);
      break;
    }
  }
  if (free <= 0) return 0;
  // v * t_react + v^2 / (2 a) <= free  =>  the largest such v.
  const double v_max = -a * t + std::sqrt(a * a * t * t + 2 * a * free);
  return sign * std::min(speed, v_max);
}

SafetyOptions ForMovingObstacles(const SafetyOptions& options) {
  // v * 2t + v^2 / (2 * a / 2) = 2 * (v * t + v^2 / (2 a)).
  SafetyOptions moving = options;
  moving.reaction_time_s *= 2;
  moving.deceleration_mps2 /= 2;
  return moving;
}

}  // namespace saviour::navigation
