#include "saviour/navigation/safety.h"

#include <algorithm>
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

// Whether the disc centred at `centre`, needing `clearance`, touches a point: inside the
// clearance and closer than now (a point the robot is already next to only blocks motion
// towards it, so it can always back or turn away).
bool Touches(const Vec2& centre, double clearance, const std::vector<Vec2>& points) {
  for (const Vec2& point : points) {
    if (!point.allFinite()) continue;
    const double distance = (point - centre).norm();
    if (distance < clearance && distance < point.norm() - 1e-9) return true;
  }
  return false;
}

// How far the robot goes at `speed` for the reaction time and then braking to a stop.
double BrakingDistance(double speed, const SafetyOptions& options) {
  return speed * options.reaction_time_s + speed * speed / (2 * options.deceleration_mps2);
}

// The time the robot, at `speed` for the reaction time and then braking, takes to cover
// `distance` (no more than its braking distance).
double TimeToCover(double distance, double speed, const SafetyOptions& options) {
  if (speed <= 0) return 0;
  const double reacting = speed * options.reaction_time_s;
  if (distance <= reacting) return distance / speed;
  const double a = options.deceleration_mps2;
  const double braked = std::min(distance - reacting, speed * speed / (2 * a));
  // braked = speed * tau - a tau^2 / 2, the earlier root (at the stop the root's argument is
  // 0 and may round below it).
  const double root = std::sqrt(std::max(0.0, speed * speed - 2 * a * braked));
  return options.reaction_time_s + (speed - root) / a;
}

}  // namespace

double LimitSpeed(double requested_mps, double angular_rps,
                  const std::vector<Vec2>& points_robot_frame, const SafetyOptions& options) {
  if (requested_mps == 0) return 0;
  const double sign = requested_mps > 0 ? 1.0 : -1.0;
  const double speed = std::abs(requested_mps);
  const double clearance = options.robot_radius_m + options.margin_m;
  const double a = options.deceleration_mps2, t = options.reaction_time_s;
  const double needed = BrakingDistance(speed, options);
  const double curvature = std::isfinite(angular_rps) ? angular_rps / speed : 0.0;
  // How far along the arc the disc stays clear (up to what braking from `speed` needs).
  double free = needed + kStep;
  for (double s = kStep; s <= needed + kStep; s += kStep) {
    if (Touches(AlongArc(s, curvature, sign), clearance, points_robot_frame)) {
      free = std::max(0.0, s - kStep);
      break;
    }
  }
  if (free <= 0) return 0;
  // v * t_react + v^2 / (2 a) <= free  =>  the largest such v.
  const double v_max = -a * t + std::sqrt(a * a * t * t + 2 * a * free);
  return sign * std::min(speed, v_max);
}

double LimitSpeedAmongMoving(double requested_mps, double angular_rps,
                             const std::vector<Vec2>& points_robot_frame,
                             const SafetyOptions& options, double scan_age_s) {
  if (requested_mps == 0 || points_robot_frame.empty()) return requested_mps;
  const double sign = requested_mps > 0 ? 1.0 : -1.0;
  const double requested = std::abs(requested_mps);
  // The arc stays that of the request, whatever speed is allowed on it.
  const double curvature = std::isfinite(angular_rps) ? angular_rps / requested : 0.0;
  const double clearance = options.robot_radius_m + options.margin_m +
                           options.moving_obstacle_speed_mps * std::max(0.0, scan_age_s);
  auto can_stop_from = [&](double speed) {
    const double needed = BrakingDistance(speed, options);
    for (double s = kStep; s <= needed + kStep; s += kStep) {
      const double time = TimeToCover(std::min(s, needed), speed, options);
      const double grown = clearance + options.moving_obstacle_speed_mps * time;
      if (Touches(AlongArc(s, curvature, sign), grown, points_robot_frame)) return false;
    }
    return true;
  };
  if (can_stop_from(requested)) return requested_mps;
  // Slower needs less room and less time: bisect for the fastest speed that can stop.
  double low = 0, high = requested;
  for (int i = 0; i < 12; ++i) {
    const double mid = (low + high) / 2;
    (can_stop_from(mid) ? low : high) = mid;
  }
  return sign * low;
}

}  // namespace saviour::navigation
