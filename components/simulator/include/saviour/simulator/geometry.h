// Planar geometry for the simulator: poses, segments, and the exact predicates the laser, the
// collision check and the radio model are built on. Plain value types and pure functions;
// thread-safe.
#ifndef SAVIOUR_SIMULATOR_GEOMETRY_H_
#define SAVIOUR_SIMULATOR_GEOMETRY_H_

#include <Eigen/Core>
#include <optional>

namespace saviour::simulator {

using Vec2 = Eigen::Vector2d;

// A pose in the plane: position in m, heading in rad (counter-clockwise from +x).
struct Pose2 {
  double x_m = 0;
  double y_m = 0;
  double yaw_rad = 0;
  Vec2 position() const { return {x_m, y_m}; }
};

struct Segment {
  Vec2 a;
  Vec2 b;
};

// A disc, e.g. a robot's footprint as other robots' lasers see it.
struct Circle {
  Vec2 center;
  double radius_m = 0;
};

// z component of the 3D cross product.
inline double Cross(const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); }

// Returns the angle wrapped into [-pi, pi).
double NormalizeAngle(double angle_rad);

// Distance t >= 0 along the ray origin + t * direction (|direction| = 1) to its first contact
// with `segment`; nullopt if the ray misses. A ray parallel to the segment misses it.
std::optional<double> RaySegmentDistance(const Vec2& origin, const Vec2& direction,
                                         const Segment& segment);

// As RaySegmentDistance, for a circle; a ray starting inside the circle hits at t = 0.
std::optional<double> RayCircleDistance(const Vec2& origin, const Vec2& direction,
                                        const Circle& circle);

// A wall of thickness 2 half_thickness_m around `segment`: a rectangle, reaching extend_a_m
// beyond a and extend_b_m beyond b (half the thickness where another wall joins, so corners
// close; 0 at a free end, a door jamb, so the opening keeps its width). Half thickness 0 is
// the bare segment.
struct WallShape {
  Segment segment;
  double half_thickness_m = 0;
  double extend_a_m = 0;
  double extend_b_m = 0;
};

// As RaySegmentDistance, for that rectangle; a ray starting inside it hits at t = 0. A ray along
// the segment's line meets the wall's end.
std::optional<double> RayWallDistance(const Vec2& origin, const Vec2& direction,
                                      const WallShape& wall);

// Distance from `point` to that rectangle's surface, 0 inside it.
double PointWallDistance(const Vec2& point, const WallShape& wall);

// True iff the closed segments p and q share a point (touching counts).
bool SegmentsIntersect(const Segment& p, const Segment& q);

// Euclidean distance from `point` to the closest point of `segment`.
double PointSegmentDistance(const Vec2& point, const Segment& segment);

}  // namespace saviour::simulator

#endif  // SAVIOUR_SIMULATOR_GEOMETRY_H_
