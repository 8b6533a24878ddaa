#include "saviour/slam/types.h"

#include <algorithm>

namespace saviour::slam {

double NormalizeAngle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

double NormalizeLineAngle(double a) {
  a = std::fmod(a + kPi / 2.0, kPi);
  if (a < 0.0) a += kPi;
  return a - kPi / 2.0;
}

Eigen::Matrix2d Pose2::rotation() const {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

Pose2 Pose2::operator*(const Pose2& o) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return Pose2(x + c * o.x - s * o.y, y + s * o.x + c * o.y, NormalizeAngle(theta + o.theta));
}

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& p) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(theta), s = std::sin(theta);
  return Pose2(-c * x - s * y, s * x - c * y, NormalizeAngle(-theta));
}

Eigen::Vector2d Segment::direction() const {
  const Eigen::Vector2d d = end - start;
  const double n = d.norm();
  if (n < 1e-12) return Eigen::Vector2d::UnitX();
  return d / n;
}

Eigen::Vector2d Segment::normal() const {
  const Eigen::Vector2d d = direction();
  return {-d.y(), d.x()};
}

double Segment::angle() const {
  const Eigen::Vector2d d = direction();
  return NormalizeAngle(std::atan2(d.y(), d.x()));
}

Segment TransformSegment(const Pose2& pose, const Segment& s) {
  Segment out = s;
  out.start = pose * s.start;
  out.end = pose * s.end;
  return out;
}

double PointToSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  double t = l2 > 1e-18 ? (p - a).dot(ab) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace saviour::slam
