#include "saviour/navigation/safety.h"

#include <algorithm>
#include <cmath>

namespace saviour::navigation {

namespace {

constexpr double kStep = 0.01;  // m along the arc

// `value` moved towards `target` by at most `step`.
double Approach(double value, double target, double step) {
  return value + std::clamp(target - value, -step, step);
}

// Where the robot's centre is after `distance` along the arc of curvature `curvature`
// (1/m, left positive), driving in direction `sign`.
Vec2 AlongArc(double distance, double curvature, double sign) {
  if (std::abs(curvature) < 1e-9) return Vec2(sign * distance, 0);
  const double angle = distance * curvature;
  return Vec2(sign * std::sin(angle) / curvature, (1 - std::cos(angle)) / curvature);
}

// Inside the clearance of the disc centred at `centre`, and closer than now: a point the
// robot is already next to only blocks motion towards it, so it can always back or turn away.
bool Touches(const Vec2& centre, const std::vector<Vec2>& points, double clearance) {
  for (const Vec2& point : points) {
    if (!point.allFinite()) continue;
    const double distance = (point - centre).norm();
    if (distance < clearance && distance < point.norm() - 1e-9) return true;
  }
  return false;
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
    if (Touches(AlongArc(s, curvature, sign), points_robot_frame, clearance)) {
      free = std::max(0.0, s - kStep);
      break;
    }
  }
  if (free <= 0) return 0;
  // v * t_react + v^2 / (2 a) <= free  =>  the largest such v.
  const double v_max = -a * t + std::sqrt(a * a * t * t + 2 * a * free);
  return sign * std::min(speed, v_max);
}

bool BrakingTurnIsClear(double linear_mps, double angular_now_rps, double angular_rps,
                        const std::vector<Vec2>& points_robot_frame, const SafetyOptions& options) {
  constexpr double kDt = 0.01;  // s
  const double clearance = options.robot_radius_m + options.margin_m;
  double v = linear_mps, w = angular_now_rps;
  Pose2 pose;
  while (std::abs(v) > 1e-9) {
    v = Approach(v, 0, options.deceleration_mps2 * kDt);
    w = Approach(w, angular_rps, options.angular_acceleration_rps2 * kDt);
    pose.position += v * kDt * pose.Heading();
    pose.yaw += w * kDt;
    if (Touches(pose.position, points_robot_frame, clearance)) return false;
  }
  return true;
}

SafetyOptions ForMovingObstacles(const SafetyOptions& options) {
  // v * 2t + v^2 / (2 * a / 2) = 2 * (v * t + v^2 / (2 a)).
  SafetyOptions moving = options;
  moving.reaction_time_s *= 2;
  moving.deceleration_mps2 /= 2;
  return moving;
}

}  // namespace saviour::navigation
