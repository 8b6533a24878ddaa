#include "saviour/navigation/safety.h"

#include <cmath>
#include <limits>

namespace saviour::navigation {

double LimitSpeed(double requested_mps, const std::vector<Vec2>& points_robot_frame,
                  const SafetyOptions& options) {
  if (requested_mps == 0) return 0;
  const double sign = requested_mps > 0 ? 1.0 : -1.0;
  const double half_width = options.robot_radius_m + options.margin_m;
  // Free distance along the direction of travel within the robot's swept corridor.
  double free = std::numeric_limits<double>::infinity();
  for (const Vec2& point : points_robot_frame) {
    if (!point.allFinite()) continue;
    const double ahead = sign * point.x();
    if (std::abs(point.y()) > half_width || ahead < 0) continue;
    // How far the disc's front can move before touching this point.
    const double reach = ahead - std::sqrt(half_width * half_width - point.y() * point.y());
    free = std::min(free, reach);
  }
  if (free <= 0) return 0;
  // v * t_react + v^2 / (2 a) <= free  =>  the largest such v.
  const double a = options.deceleration_mps2, t = options.reaction_time_s;
  const double v_max = -a * t + std::sqrt(a * a * t * t + 2 * a * free);
  return sign * std::min(std::abs(requested_mps), v_max);
}

}  // namespace saviour::navigation
