// Plain 2-D geometry for the operator station: points, poses, rigid transforms and line
// segments in the shared `map` frame. Value types, no DDS; thread-compatible.
#ifndef SAVIOUR_COMSTATION_GEOMETRY_H_
#define SAVIOUR_COMSTATION_GEOMETRY_H_

#include <Eigen/Core>
#include <cmath>

namespace saviour::comstation {

using Vec2 = Eigen::Vector2d;

// A planar pose: position (m) and heading (rad, counter-clockwise from +x).
struct Pose2 {
  Vec2 position = Vec2::Zero();
  double yaw_rad = 0.0;
};

// A rigid motion of the plane: p' = R(yaw) p + translation. Named by what it maps, e.g.
// `map_from_robot` takes a point in a robot's own frame into the merged map's.
struct Rigid2 {
  Vec2 translation = Vec2::Zero();
  double yaw_rad = 0.0;

  Vec2 operator*(const Vec2& p) const {
    const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
    return Vec2(c * p.x() - s * p.y(), s * p.x() + c * p.y()) + translation;
  }
  Pose2 operator*(const Pose2& pose) const {
    return {*this * pose.position, pose.yaw_rad + yaw_rad};
  }
  Rigid2 Inverse() const {
    const double c = std::cos(-yaw_rad), s = std::sin(-yaw_rad);
    return {
        -Vec2(c * translation.x() - s * translation.y(), s * translation.x() + c * translation.y()),
        -yaw_rad};
  }
  bool IsIdentity() const { return translation.isZero(0.0) && yaw_rad == 0.0; }
};

// A wall line from `start` to `end` (m, map frame) with the SLAM's confidence in it.
struct Segment {
  Vec2 start = Vec2::Zero();
  Vec2 end = Vec2::Zero();
  double weight = 1.0;

  double Length() const { return (end - start).norm(); }
};

inline bool IsFinite(const Vec2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }
inline bool IsFinite(const Segment& s) {
  return IsFinite(s.start) && IsFinite(s.end) && std::isfinite(s.weight);
}

// Wraps an angle into (-pi, pi].
inline double WrapAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

}  // namespace saviour::comstation

#endif  // SAVIOUR_COMSTATION_GEOMETRY_H_
