#include "conversion.h"

#include <cmath>

namespace saviour::slam {
namespace {

geometry_msgs::msg::Point Point(const Eigen::Vector2d& p) {
  geometry_msgs::msg::Point out;
  out.x(p.x());
  out.y(p.y());
  out.z(0.0);
  return out;
}

geometry_msgs::msg::Pose ToPose(const Pose2& p) {
  geometry_msgs::msg::Pose pose;
  pose.position().x(p.x);
  pose.position().y(p.y);
  pose.position().z(0.0);
  pose.orientation(QuaternionFromYaw(p.theta));
  return pose;
}

std_msgs::msg::ColorRGBA Color(float r, float g, float b, float a = 1.0f) {
  std_msgs::msg::ColorRGBA c;
  c.r(r);
  c.g(g);
  c.b(b);
  c.a(a);
  return c;
}

visualization_msgs::msg::Marker BaseMarker(const std::string& ns, int32_t id, int32_t type,
                                           int64_t stamp_ns) {
  visualization_msgs::msg::Marker m;
  m.header().stamp(StampFromNs(stamp_ns));
  m.header().frame_id("map");
  m.ns(ns);
  m.id(id);
  m.type(type);
  m.action(visualization_msgs::msg::Marker_Constants::ADD);
  m.pose().orientation().w(1.0);
  m.scale().x(1.0);
  m.scale().y(1.0);
  m.scale().z(1.0);
  return m;
}

}  // namespace

const char* ScanProblemName(ScanProblem problem) {
  switch (problem) {
    case ScanProblem::kNone:
      return "none";
    case ScanProblem::kBadGeometry:
      return "bad_geometry";
    case ScanProblem::kWrongBeamCount:
      return "wrong_beam_count";
    case ScanProblem::kTooManyNan:
      return "nan";
    case ScanProblem::kNoReturns:
      return "no_returns";
    case ScanProblem::kCount:
      break;
  }
  return "unknown";
}

ScanProblem FromLaserScan(const sensor_msgs::msg::LaserScan& msg, const ScanCheckOptions& options,
                          LaserScan* scan, std::string* detail) {
  const double angle_min = msg.angle_min(), angle_max = msg.angle_max();
  const double increment = msg.angle_increment();
  const double range_min = msg.range_min(), range_max = msg.range_max();
  if (!std::isfinite(angle_min) || !std::isfinite(angle_max) || !std::isfinite(increment) ||
      increment <= 0.0 || angle_max < angle_min || angle_max - angle_min > 2.0 * kPi + increment) {
    *detail = "angles min " + std::to_string(angle_min) + " max " + std::to_string(angle_max) +
              " increment " + std::to_string(increment) + " do not describe a scan";
    return ScanProblem::kBadGeometry;
  }
  if (!std::isfinite(range_max) || range_max <= 0.0 || !std::isfinite(range_min) ||
      range_min < 0.0 || range_min >= range_max) {
    *detail = "range_min " + std::to_string(range_min) + " / range_max " +
              std::to_string(range_max) + " are not a valid range interval";
    return ScanProblem::kBadGeometry;
  }
  const size_t n = msg.ranges().size();
  const double implied = (angle_max - angle_min) / increment + 1.0;
  if (n < 2 || std::abs(static_cast<double>(n) - implied) > 1.01 ||
      (options.expected_beams > 0 && n != static_cast<size_t>(options.expected_beams))) {
    *detail = std::to_string(n) + " ranges, the angles imply " +
              std::to_string(static_cast<long>(std::lround(implied)));
    if (options.expected_beams > 0) {
      *detail += ", expected " + std::to_string(options.expected_beams);
    }
    return ScanProblem::kWrongBeamCount;
  }
  size_t nan = 0, returns = 0;
  for (float r : msg.ranges()) {
    if (std::isnan(r)) {
      ++nan;
    } else if (r >= range_min && r < range_max) {
      ++returns;
    }
  }
  if (static_cast<double>(nan) > options.max_nan_fraction * static_cast<double>(n)) {
    *detail = std::to_string(nan) + " of " + std::to_string(n) + " ranges are NaN";
    return ScanProblem::kTooManyNan;
  }
  if (returns == 0) {
    *detail = "none of the " + std::to_string(n) + " beams has a return below range_max " +
              std::to_string(range_max) + " m";
    return ScanProblem::kNoReturns;
  }
  scan->angle_min_rad = angle_min;
  scan->angle_increment_rad = increment;
  scan->max_range_m = range_max;
  scan->ranges_m.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const float r = msg.ranges()[i];
    scan->ranges_m[i] = std::isfinite(r) && r >= range_min ? r : NAN;
  }
  detail->clear();
  return ScanProblem::kNone;
}

bool FromOdometry(const nav_msgs::msg::Odometry& msg, Pose2* pose, std::string* detail) {
  const auto& p = msg.pose().pose();
  if (!std::isfinite(p.position().x()) || !std::isfinite(p.position().y())) {
    *detail = "position is not finite";
    return false;
  }
  double yaw = 0.0;
  if (!YawFromQuaternion(p.orientation(), &yaw)) {
    *detail = "orientation is not a unit quaternion";
    return false;
  }
  *pose = Pose2(p.position().x(), p.position().y(), yaw);
  return true;
}

geometry_msgs::msg::PoseStamped ToPoseStamped(const Pose2& map_from_robot, int64_t stamp_ns) {
  geometry_msgs::msg::PoseStamped msg;
  msg.header().stamp(StampFromNs(stamp_ns));
  msg.header().frame_id("map");
  msg.pose(ToPose(map_from_robot));
  return msg;
}

nav_msgs::msg::Odometry ToMapOdometry(const Pose2& map_from_robot, int64_t stamp_ns,
                                      const std::string& robot_id,
                                      const geometry_msgs::msg::Twist& twist) {
  nav_msgs::msg::Odometry msg;
  msg.header().stamp(StampFromNs(stamp_ns));
  msg.header().frame_id("map");
  msg.child_frame_id(robot_id + "/base_link");
  msg.pose().pose(ToPose(map_from_robot));
  // Of the order of the matcher's error on the benchmark logs (a few cm, a few tenths of a
  // degree); z, roll and pitch are fixed in 2D.
  std::array<double, 36> pose_cov{};
  pose_cov[0] = pose_cov[7] = 0.03 * 0.03;
  pose_cov[14] = pose_cov[21] = pose_cov[28] = 1e6;
  pose_cov[35] = 0.005 * 0.005;
  msg.pose().covariance(pose_cov);
  msg.twist().twist(twist);
  return msg;
}

saviour_msgs::msg::LineSegment ToLineSegment(const Segment& segment) {
  saviour_msgs::msg::LineSegment out;
  out.start(Point(segment.start));
  out.end(Point(segment.end));
  out.rms_residual(static_cast<float>(segment.rms_m));
  out.weight(static_cast<float>(std::max(0.0, segment.weight)));
  out.point_count(static_cast<uint32_t>(std::max(0, segment.num_points)));
  return out;
}

saviour_msgs::msg::MapSegment ToMapSegment(const std::string& robot_id, uint32_t sequence_number,
                                           int64_t stamp_ns, const Pose2& map_from_robot,
                                           const std::vector<Segment>& segments) {
  saviour_msgs::msg::MapSegment msg;
  msg.robot_id(robot_id);
  msg.header().stamp(StampFromNs(stamp_ns));
  msg.header().frame_id("map");
  msg.sequence_number(sequence_number);
  msg.robot_pose(ToPose(map_from_robot));
  msg.segments().reserve(segments.size());
  for (const Segment& s : segments) msg.segments().push_back(ToLineSegment(s));
  return msg;
}

saviour_msgs::msg::SegmentMap ToSegmentMap(const std::string& robot_id,
                                           uint32_t last_sequence_number, int64_t stamp_ns,
                                           const SegmentMap& map) {
  saviour_msgs::msg::SegmentMap msg;
  msg.robot_id(robot_id);
  msg.header().stamp(StampFromNs(stamp_ns));
  msg.header().frame_id("map");
  msg.last_sequence_number(last_sequence_number);
  msg.segments().reserve(map.alive_count());
  for (const MapSegment& m : map.segments()) {
    if (m.alive) msg.segments().push_back(ToLineSegment(m.segment));
  }
  return msg;
}

nav_msgs::msg::Path ToPath(const std::vector<TrajectoryPoint>& trajectory, int64_t stamp_ns,
                           double min_spacing_m) {
  nav_msgs::msg::Path path;
  path.header().stamp(StampFromNs(stamp_ns));
  path.header().frame_id("map");
  const double min_turn = DegToRad(5.0);
  for (size_t i = 0; i < trajectory.size(); ++i) {
    const TrajectoryPoint& p = trajectory[i];
    if (!path.poses().empty() && i + 1 < trajectory.size()) {
      const auto& last = path.poses().back().pose();
      double last_yaw = 0.0;
      YawFromQuaternion(last.orientation(), &last_yaw);
      const double d = std::hypot(p.pose.x - last.position().x(), p.pose.y - last.position().y());
      if (d < min_spacing_m && std::abs(NormalizeAngle(p.pose.theta - last_yaw)) < min_turn) {
        continue;
      }
    }
    path.poses().push_back(
        ToPoseStamped(p.pose, static_cast<int64_t>(std::llround(p.time_s * 1e9))));
  }
  return path;
}

visualization_msgs::msg::MarkerArray ToMarkers(const std::string& robot_id, int64_t stamp_ns,
                                               const SegmentMap& map, const Pose2& map_from_robot,
                                               const nav_msgs::msg::Path& path) {
  namespace constants = visualization_msgs::msg::Marker_Constants;
  visualization_msgs::msg::MarkerArray array;
  auto segments = BaseMarker(robot_id + "/segments", 0, constants::LINE_LIST, stamp_ns);
  segments.scale().x(0.05);  // line width, m
  segments.color(Color(0.1f, 0.3f, 0.9f));
  segments.points().reserve(2 * map.alive_count());
  for (const MapSegment& m : map.segments()) {
    if (!m.alive) continue;
    segments.points().push_back(Point(m.segment.start));
    segments.points().push_back(Point(m.segment.end));
  }
  array.markers().push_back(std::move(segments));

  auto pose = BaseMarker(robot_id + "/pose", 0, constants::ARROW, stamp_ns);
  pose.pose(ToPose(map_from_robot));
  pose.scale().x(0.6);  // arrow length, width, height
  pose.scale().y(0.15);
  pose.scale().z(0.15);
  pose.color(Color(0.9f, 0.2f, 0.1f));
  array.markers().push_back(std::move(pose));

  auto line = BaseMarker(robot_id + "/trajectory", 0, constants::LINE_STRIP, stamp_ns);
  line.scale().x(0.03);
  line.color(Color(0.2f, 0.7f, 0.2f));
  line.points().reserve(path.poses().size());
  for (const auto& p : path.poses()) line.points().push_back(p.pose().position());
  array.markers().push_back(std::move(line));
  return array;
}

}  // namespace saviour::slam
