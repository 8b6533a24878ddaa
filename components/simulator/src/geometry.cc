#include "saviour/simulator/geometry.h"

#include <algorithm>
#include <cmath>

namespace saviour::simulator {

double NormalizeAngle(double angle_rad) {
  double a = std::fmod(angle_rad + M_PI, 2 * M_PI);
  if (a < 0) {
    a += 2 * M_PI;
  }
  return a - M_PI;
}

std::optional<double> RaySegmentDistance(const Vec2& origin, const Vec2& direction,
                                         const Segment& segment) {
  const Vec2 edge = segment.b - segment.a;
  const double denom = Cross(direction, edge);
  if (std::abs(denom) < 1e-12) {
    return std::nullopt;
  }
  const Vec2 to_a = segment.a - origin;
  const double t = Cross(to_a, edge) / denom;
  const double u = Cross(to_a, direction) / denom;
  if (t < 0 || u < 0 || u > 1) {
    return std::nullopt;
  }
  return t;
}

std::optional<double> RayCircleDistance(const Vec2& origin, const Vec2& direction,
                                        const Circle& circle) {
  const Vec2 to_center = circle.center - origin;
  const double c = to_center.squaredNorm() - circle.radius_m * circle.radius_m;
  if (c <= 0) {
    return 0.0;
  }
  const double b = to_center.dot(direction);
  const double discriminant = b * b - c;
  if (b <= 0 || discriminant < 0) {
    return std::nullopt;
  }
  return b - std::sqrt(discriminant);
}

namespace {
int Orientation(const Vec2& p, const Vec2& q, const Vec2& r) {
  const double v = Cross(q - p, r - p);
  if (std::abs(v) < 1e-12) {
    return 0;
  }
  return v > 0 ? 1 : -1;
}
bool OnSegment(const Vec2& p, const Vec2& q, const Vec2& r) {  // q collinear with p-r
  return q.x() <= std::max(p.x(), r.x()) + 1e-12 && q.x() >= std::min(p.x(), r.x()) - 1e-12 &&
         q.y() <= std::max(p.y(), r.y()) + 1e-12 && q.y() >= std::min(p.y(), r.y()) - 1e-12;
}
}  // namespace

bool SegmentsIntersect(const Segment& p, const Segment& q) {
  const int o1 = Orientation(p.a, p.b, q.a);
  const int o2 = Orientation(p.a, p.b, q.b);
  const int o3 = Orientation(q.a, q.b, p.a);
  const int o4 = Orientation(q.a, q.b, p.b);
  if (o1 != o2 && o3 != o4) {
    return true;
  }
  if (o1 == 0 && OnSegment(p.a, q.a, p.b)) {
    return true;
  }
  if (o2 == 0 && OnSegment(p.a, q.b, p.b)) {
    return true;
  }
  if (o3 == 0 && OnSegment(q.a, p.a, q.b)) {
    return true;
  }
  if (o4 == 0 && OnSegment(q.a, p.b, q.b)) {
    return true;
  }
  return false;
}

double PointSegmentDistance(const Vec2& point, const Segment& segment) {
  const Vec2 edge = segment.b - segment.a;
  const double length2 = edge.squaredNorm();
  if (length2 == 0) {
    return (point - segment.a).norm();
  }
  const double u = std::clamp((point - segment.a).dot(edge) / length2, 0.0, 1.0);
  return (point - (segment.a + u * edge)).norm();
}

namespace {

// The wall's rectangle: its centre, unit axis along the segment, and half extents.
struct WallBox {
  Vec2 centre, along;
  double half_length, half_width;
};

WallBox BoxOf(const WallShape& wall) {
  const Segment& s = wall.segment;
  const Vec2 edge = s.b - s.a;
  const double length = edge.norm();
  const Vec2 along = length > 0 ? Vec2(edge / length) : Vec2(1, 0);
  const Vec2 a = s.a - along * wall.extend_a_m, b = s.b + along * wall.extend_b_m;
  return {(a + b) / 2, along, (b - a).norm() / 2, wall.half_thickness_m};
}

}  // namespace

std::optional<double> RayWallDistance(const Vec2& origin, const Vec2& direction,
                                      const WallShape& wall) {
  if (wall.half_thickness_m <= 0) {
    return RaySegmentDistance(origin, direction, wall.segment);
  }
  if (PointWallDistance(origin, wall) == 0) {
    return 0.0;
  }
  // From outside, the first contact is on one of the rectangle's four sides.
  const WallBox box = BoxOf(wall);
  const Vec2 u = box.along * box.half_length;
  const Vec2 v = Vec2(-box.along.y(), box.along.x()) * box.half_width;
  const Vec2 corners[4] = {box.centre - u - v, box.centre + u - v, box.centre + u + v,
                           box.centre - u + v};
  std::optional<double> best;
  for (int i = 0; i < 4; ++i) {
    auto t = RaySegmentDistance(origin, direction, {corners[i], corners[(i + 1) % 4]});
    if (t && (!best || *t < *best)) {
      best = t;
    }
  }
  return best;
}

double PointWallDistance(const Vec2& point, const WallShape& wall) {
  if (wall.half_thickness_m <= 0) {
    return PointSegmentDistance(point, wall.segment);
  }
  const WallBox box = BoxOf(wall);
  const Vec2 d = point - box.centre;
  const double along = std::abs(d.dot(box.along)) - box.half_length;
  const double across = std::abs(Cross(box.along, d)) - box.half_width;
  return Vec2(std::max(along, 0.0), std::max(across, 0.0)).norm();
}

}  // namespace saviour::simulator
