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

// Whether the disc at `centre` is inside the clearance of a point and closer to it than now: a
// point the robot is already next to only blocks motion towards it, so it can always back or
// turn away.
bool Touches(const Vec2& centre, const std::vector<Vec2>& points, double clearance) {
  for (const Vec2& point : points) {
    if (!point.allFinite()) continue;
    const double distance = (point - centre).norm();
    if (distance < clearance && distance < point.norm() - 1e-9) return true;
  }
  return false;
}

// Whether braking from `speed_mps` (signed) to a stop while turning at `angular_rps` keeps
// the disc clear.
bool BrakingPathClear(double speed_mps, double angular_rps, const std::vector<Vec2>& points,
                      const SafetyOptions& options) {
  const double sign = speed_mps > 0 ? 1.0 : -1.0, speed = std::abs(speed_mps);
  const double clearance = options.robot_radius_m + options.margin_m;
  const double dt = kStep / speed;  // at most one step of path per time step
  Vec2 centre = Vec2::Zero();
  double yaw = 0;
  for (double t = dt;; t += dt) {
    const double v = speed - options.deceleration_mps2 * std::max(0.0, t - options.reaction_time_s);
    if (v <= 0) return true;
    yaw += angular_rps * dt;
    centre += sign * v * dt * Vec2(std::cos(yaw), std::sin(yaw));
    if (Touches(centre, points, clearance)) return false;
  }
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

double LimitTurnWhileBraking(double current_mps, double angular_rps,
                             const std::vector<Vec2>& points_robot_frame,
                             const SafetyOptions& options) {
  if (!std::isfinite(angular_rps)) return 0;
  if (std::abs(current_mps) < 1e-3) return angular_rps;
  constexpr int kSteps = 8;  // tried from the full rate down to straight
  for (int k = 0; k <= kSteps; ++k) {
    const double rate = angular_rps * (kSteps - k) / kSteps;
    if (BrakingPathClear(current_mps, rate, points_robot_frame, options)) return rate;
  }
  return 0;
}

}  // namespace saviour::navigation
