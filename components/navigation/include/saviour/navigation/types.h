// Plain 2-D types the navigation library works in: poses, segments, obstacles. Map frame,
// metres and radians throughout.
#ifndef SAVIOUR_NAVIGATION_TYPES_H_
#define SAVIOUR_NAVIGATION_TYPES_H_

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace saviour::navigation {

using Vec2 = Eigen::Vector2d;

struct Pose2 {
  Vec2 position = Vec2::Zero();
  double yaw = 0;
  Vec2 Heading() const { return Vec2(std::cos(yaw), std::sin(yaw)); }
  // A point given in this pose's frame (x forward) in the frame the pose is in, and back.
  Vec2 Apply(const Vec2& p) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return position + Vec2(c * p.x() - s * p.y(), s * p.x() + c * p.y());
  }
  Vec2 ApplyInverse(const Vec2& p) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    const Vec2 d = p - position;
    return Vec2(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  }
};

struct Segment2 {
  Vec2 start, end;
};

// The point of `segment` nearest to `point`.
inline Vec2 ClosestPoint(const Segment2& segment, const Vec2& point) {
  const Vec2 direction = segment.end - segment.start;
  const double length_squared = direction.squaredNorm();
  if (length_squared < 1e-12) return segment.start;
  const double t = std::clamp((point - segment.start).dot(direction) / length_squared, 0.0, 1.0);
  return segment.start + t * direction;
}

// Angle wrapped into (-pi, pi].
inline double WrapAngle(double angle) { return std::remainder(angle, 2 * M_PI); }

}  // namespace saviour::navigation

#endif  // SAVIOUR_NAVIGATION_TYPES_H_
