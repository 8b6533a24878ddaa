#include "conversion.h"

#include <cmath>

#include "saviour/dds/message_conversions.h"

namespace saviour::navigation {
namespace {

bool Finite(const geometry_msgs::msg::Point& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

geometry_msgs::msg::Point Point(const Vec2& v) {
  geometry_msgs::msg::Point p;
  p.x(v.x());
  p.y(v.y());
  p.z(0.0);
  return p;
}

}  // namespace

Result<Pose2> FromPose(const geometry_msgs::msg::Pose& msg) {
  if (!Finite(msg.position())) return Status::Error("pose position is not finite");
  double yaw = 0;
  if (!dds::YawFromQuaternion(msg.orientation(), &yaw)) {
    return Status::Error("pose orientation is not a unit quaternion");
  }
  return Pose2{Vec2(msg.position().x(), msg.position().y()), yaw};
}

Result<Pose2> FromPoseStamped(const geometry_msgs::msg::PoseStamped& msg) {
  return FromPose(msg.pose());
}

std::vector<Segment2> FromLineSegments(const std::vector<saviour_msgs::msg::LineSegment>& lines) {
  std::vector<Segment2> segments;
  segments.reserve(lines.size());
  for (const auto& line : lines) {
    if (!Finite(line.start()) || !Finite(line.end())) continue;
    segments.push_back(
        {Vec2(line.start().x(), line.start().y()), Vec2(line.end().x(), line.end().y())});
  }
  return segments;
}

Result<Order> FromOperatorCommand(const saviour_msgs::msg::OperatorCommand& msg) {
  namespace C = saviour_msgs::msg::OperatorCommand_Constants;
  Order order;
  switch (msg.kind()) {
    case C::KIND_STOP:
      order.kind = Order::Kind::kStop;
      return order;
    case C::KIND_RESUME:
      order.kind = Order::Kind::kResume;
      return order;
    case C::KIND_TELEOP:
      order.kind = Order::Kind::kTeleop;
      return order;
    case C::KIND_GOAL: {
      if (!Finite(msg.goal().position())) return Status::Error("goal is not finite");
      order.kind = Order::Kind::kGoal;
      order.goal = Vec2(msg.goal().position().x(), msg.goal().position().y());
      return order;
    }
    case C::KIND_PATH: {
      order.kind = Order::Kind::kPath;
      for (const auto& pose : msg.path()) {
        if (!Finite(pose.position())) return Status::Error("path has a non-finite waypoint");
        order.path.emplace_back(pose.position().x(), pose.position().y());
      }
      return order;
    }
    case C::KIND_MODE: {
      if (msg.mode() > static_cast<uint8_t>(Mode::kStuck)) {
        return Status::Error("unknown mode " + std::to_string(msg.mode()));
      }
      order.kind = Order::Kind::kMode;
      order.mode = static_cast<Mode>(msg.mode());
      return order;
    }
    default:
      return Status::Error("unknown command kind " + std::to_string(msg.kind()));
  }
}

std::vector<Neighbour> FromLinkReport(const saviour_msgs::msg::LinkReport& msg,
                                      const std::map<std::string, Vec2>& positions) {
  std::vector<Neighbour> neighbours;
  for (const auto& link : msg.links()) {
    auto it = positions.find(link.neighbour_id());
    if (it == positions.end() || !std::isfinite(link.signal_dbm())) continue;
    neighbours.push_back({it->second, link.signal_dbm()});
  }
  return neighbours;
}

visualization_msgs::msg::MarkerArray ForceMarkers(const std::string& robot_id, const Pose2& pose,
                                                  const ForceBreakdown& forces, int64_t stamp_ns) {
  struct Arrow {
    const char* name;
    Vec2 force;
    float r, g, b;
  };
  const Arrow arrows[] = {
      {"walls", forces.walls, 0.9f, 0.2f, 0.2f},
      {"goal", forces.goal, 0.2f, 0.9f, 0.2f},
      {"robots", forces.robots, 0.9f, 0.5f, 0.1f},
      {"uncleared", forces.uncleared, 0.2f, 0.6f, 0.9f},
      {"victims", forces.victims, 0.9f, 0.9f, 0.2f},
      {"repellers", forces.repellers, 0.6f, 0.3f, 0.8f},
      {"access", forces.access, 0.3f, 0.9f, 0.9f},
      {"total", forces.Total(), 1.0f, 1.0f, 1.0f},
  };
  visualization_msgs::msg::MarkerArray markers;
  int32_t id = 0;
  for (const Arrow& arrow : arrows) {
    visualization_msgs::msg::Marker m;
    m.header().stamp(dds::StampFromNs(stamp_ns));
    m.header().frame_id("map");
    m.ns(robot_id + "/force/" + arrow.name);
    m.id(id++);
    m.type(visualization_msgs::msg::Marker_Constants::ARROW);
    m.action(visualization_msgs::msg::Marker_Constants::ADD);
    m.pose().orientation().w(1.0);
    m.points({Point(pose.position), Point(pose.position + arrow.force)});
    m.scale().x(0.05);  // shaft diameter
    m.scale().y(0.1);   // head diameter
    m.scale().z(0.1);
    m.color().r(arrow.r);
    m.color().g(arrow.g);
    m.color().b(arrow.b);
    m.color().a(1.0f);
    markers.markers().push_back(m);
  }
  return markers;
}

geometry_msgs::msg::PoseArray ToPoseArray(const std::vector<Vec2>& points, int64_t stamp_ns) {
  geometry_msgs::msg::PoseArray array;
  array.header().stamp(dds::StampFromNs(stamp_ns));
  array.header().frame_id("map");
  for (const Vec2& point : points) {
    geometry_msgs::msg::Pose pose;
    pose.position(Point(point));
    pose.orientation().w(1.0);
    array.poses().push_back(pose);
  }
  return array;
}

}  // namespace saviour::navigation
