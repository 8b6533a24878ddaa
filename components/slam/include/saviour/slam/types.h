// Plain geometric types shared by every SLAM stage: a 2D rigid transform, a line segment with
// its fit statistics, and a laser scan. Value types; no shared state, safe to copy between
// threads.
#ifndef SAVIOUR_SLAM_TYPES_H_
#define SAVIOUR_SLAM_TYPES_H_

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace saviour::slam {

constexpr double kPi = 3.14159265358979323846;
inline double DegToRad(double deg) { return deg * kPi / 180.0; }
inline double RadToDeg(double rad) { return rad * 180.0 / kPi; }

// Returns `angle_rad` wrapped into [-pi, pi).
double NormalizeAngle(double angle_rad);
// Returns `angle_rad` wrapped into [-pi/2, pi/2): the angle between two undirected lines.
double NormalizeLineAngle(double angle_rad);

// A rigid transform in the plane. Named by what it maps, e.g. `world_from_robot`.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  // radians, counter-clockwise

  Pose2() = default;
  Pose2(double x_m, double y_m, double theta_rad) : x(x_m), y(y_m), theta(theta_rad) {}

  Eigen::Vector2d translation() const { return {x, y}; }
  Eigen::Matrix2d rotation() const;
  // Returns this * other (apply `other` first).
  Pose2 operator*(const Pose2& other) const;
  // Maps a point through the transform.
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const;
  Pose2 inverse() const;
};

// A line segment fitted to laser points. Endpoints are the projections of the first and last
// points of the run onto the fitted line, in whatever frame the producer states.
struct Segment {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  double rms_m = 0.0;   // rms orthogonal residual of the points to the fitted line
  int num_points = 0;   // points that support the segment
  double weight = 0.0;  // length / (rms + epsilon): long, clean segments count more

  double length() const { return (end - start).norm(); }
  Eigen::Vector2d midpoint() const { return 0.5 * (start + end); }
  // Unit vector from start to end (x axis if degenerate).
  Eigen::Vector2d direction() const;
  // Unit normal (direction rotated by +90 degrees).
  Eigen::Vector2d normal() const;
  // Direction angle in [-pi, pi).
  double angle() const;
};

// Returns `segment` mapped through `pose`; fit statistics are kept.
Segment TransformSegment(const Pose2& pose, const Segment& segment);

// Distance from `p` to the closed segment [a, b].
double PointToSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b);

// One planar laser scan. Beam i points at angle_min_rad + i * angle_increment_rad in the robot
// frame; a range that is NaN, <= the extractor's minimum or >= max_range_m means no return.
struct LaserScan {
  double angle_min_rad = -kPi / 2.0;
  double angle_increment_rad = DegToRad(1.0);
  double max_range_m = 50.0;
  std::vector<float> ranges_m;
};

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_TYPES_H_
