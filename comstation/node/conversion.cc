#include "conversion.h"

#include <cmath>

#include "saviour/dds/message_conversions.h"

namespace saviour::comstation {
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

geometry_msgs::msg::Pose ToPose(const Vec2& v, double yaw) {
  geometry_msgs::msg::Pose pose;
  pose.position(Point(v));
  pose.orientation(dds::QuaternionFromYaw(yaw));
  return pose;
}

std_msgs::msg::Header Header(int64_t stamp_ns, const std::string& frame) {
  std_msgs::msg::Header h;
  h.stamp(dds::StampFromNs(stamp_ns));
  h.frame_id(frame);
  return h;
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

std::vector<Segment> FromLineSegments(const std::vector<saviour_msgs::msg::LineSegment>& lines,
                                      size_t* dropped) {
  std::vector<Segment> segments;
  segments.reserve(lines.size());
  for (const auto& line : lines) {
    if (!Finite(line.start()) || !Finite(line.end()) || !std::isfinite(line.weight())) {
      if (dropped) ++*dropped;
      continue;
    }
    segments.push_back({Vec2(line.start().x(), line.start().y()),
                        Vec2(line.end().x(), line.end().y()), std::max(0.0f, line.weight())});
  }
  return segments;
}

RobotStatusInfo FromRobotStatus(const saviour_msgs::msg::RobotStatus& msg) {
  RobotStatusInfo s;
  s.mode = msg.mode();
  s.battery_fraction = msg.battery_fraction();
  s.battery_voltage = msg.battery_voltage();
  s.health = msg.health();
  s.health_detail = msg.health_detail();
  s.collisions = msg.collisions();
  s.last_command_id = msg.last_command_id();
  return s;
}

VictimObservation FromVictimReport(const saviour_msgs::msg::VictimReport& msg) {
  VictimObservation o;
  o.report_id = msg.victim_id();
  o.robot_id = msg.robot_id();
  o.position = Vec2(msg.position().x(), msg.position().y());
  o.confidence = msg.confidence();
  o.evidence = msg.evidence();
  o.detector = msg.detector();
  o.stamp_ns = dds::StampToNs(msg.header().stamp());
  o.jpeg = msg.snapshot().data();
  return o;
}

std::vector<Link> FromLinkReport(const saviour_msgs::msg::LinkReport& msg) {
  std::vector<Link> links;
  for (const auto& l : msg.links()) {
    if (!std::isfinite(l.signal_dbm()) || !std::isfinite(l.quality())) continue;
    links.push_back({msg.robot_id(), l.neighbour_id(), l.signal_dbm(), l.quality()});
  }
  return links;
}

std::map<std::string, std::vector<Link>> LinksFromSignalMatrix(
    const saviour_msgs::msg::SignalMatrix& msg) {
  std::map<std::string, std::vector<Link>> links;
  const size_t n = msg.node_ids().size();
  if (msg.signal_dbm().size() != n * n) return links;  // malformed: nothing
  const bool has_delivery = msg.delivery_ratio().size() == n * n;
  for (size_t i = 0; i < n; ++i) {
    std::vector<Link>& row = links[msg.node_ids()[i]];
    for (size_t j = 0; j < n; ++j) {
      const float dbm = msg.signal_dbm()[i * n + j];
      if (i == j || !std::isfinite(dbm) || dbm < msg.link_cutoff_dbm()) continue;
      const float quality = has_delivery ? msg.delivery_ratio()[i * n + j] : 1.0f;
      row.push_back(
          {msg.node_ids()[i], msg.node_ids()[j], dbm, std::isfinite(quality) ? quality : 0.0});
    }
  }
  return links;
}

std::vector<Route> FromRouteTable(const saviour_msgs::msg::RouteTable& msg) {
  std::vector<Route> routes;
  for (const auto& r : msg.routes()) {
    routes.push_back({msg.robot_id(), r.destination(), r.next_hop(), r.cost(), r.path()});
  }
  return routes;
}

std::map<std::string, Vec2> ForcesFromMarkers(const visualization_msgs::msg::MarkerArray& msg) {
  std::map<std::string, Vec2> forces;
  for (const auto& m : msg.markers()) {
    const std::string& ns = m.ns();
    const auto at = ns.find("/force/");
    if (at == std::string::npos || m.points().size() != 2) continue;
    const auto& a = m.points()[0];
    const auto& b = m.points()[1];
    if (!Finite(a) || !Finite(b)) continue;
    forces[ns.substr(at + 7)] = Vec2(b.x() - a.x(), b.y() - a.y());
  }
  return forces;
}

Result<saviour_msgs::msg::OperatorCommand> ToOperatorCommand(const Order& order,
                                                             const std::string& robot,
                                                             uint32_t command_id,
                                                             const Rigid2& robot_from_map,
                                                             int64_t stamp_ns) {
  namespace C = saviour_msgs::msg::OperatorCommand_Constants;
  saviour_msgs::msg::OperatorCommand cmd;
  cmd.robot_id(robot);
  cmd.header(Header(stamp_ns, "map"));
  cmd.command_id(command_id);
  cmd.issuer("station");
  cmd.goal().orientation().w(1.0);
  switch (order.kind) {
    case Order::Kind::kGoal:
      cmd.kind(C::KIND_GOAL);
      cmd.goal(ToPose(robot_from_map * order.goal, 0.0));
      cmd.goal().orientation().w(1.0);  // identity: any heading
      cmd.goal().orientation().z(0.0);
      break;
    case Order::Kind::kPath:
      cmd.kind(C::KIND_PATH);
      for (const Vec2& p : order.path) cmd.path().push_back(ToPose(robot_from_map * p, 0.0));
      break;
    case Order::Kind::kTeleop:
      cmd.kind(C::KIND_TELEOP);
      cmd.teleop(ToTwist(order.linear_mps, order.angular_radps));
      break;
    case Order::Kind::kMode:
      cmd.kind(C::KIND_MODE);
      cmd.mode(static_cast<uint8_t>(order.mode));
      break;
    case Order::Kind::kStop:
      cmd.kind(C::KIND_STOP);
      break;
    case Order::Kind::kResume:
      cmd.kind(C::KIND_RESUME);
      break;
    default:
      return Status::Error("not a robot command");
  }
  return cmd;
}

geometry_msgs::msg::Twist ToTwist(double linear_mps, double angular_radps) {
  geometry_msgs::msg::Twist t;
  t.linear().x(linear_mps);
  t.angular().z(angular_radps);
  return t;
}

saviour_msgs::msg::VictimReport ToVictimReport(const VictimObservation& v, int64_t stamp_ns) {
  saviour_msgs::msg::VictimReport r;
  r.victim_id(v.report_id);
  r.robot_id(v.robot_id);
  r.header(Header(stamp_ns, "map"));
  r.position(Point(v.position));
  r.confidence(static_cast<float>(v.confidence));
  r.evidence(v.evidence | saviour_msgs::msg::VictimReport_Constants::EVIDENCE_OPERATOR);
  r.detector(v.detector);
  return r;
}

nav_msgs::msg::OccupancyGrid ToOccupancyGrid(const OccupancyGrid& grid, int64_t stamp_ns) {
  nav_msgs::msg::OccupancyGrid msg;
  msg.header(Header(stamp_ns, "map"));
  msg.info().map_load_time(dds::StampFromNs(stamp_ns));
  msg.info().resolution(static_cast<float>(grid.resolution_m));
  msg.info().width(static_cast<uint32_t>(grid.width));
  msg.info().height(static_cast<uint32_t>(grid.height));
  msg.info().origin(ToPose(grid.origin, 0.0));
  msg.data(grid.data);
  return msg;
}

visualization_msgs::msg::MarkerArray ToMarkers(
    const std::vector<MergedSegment>& segments,
    const std::vector<std::pair<std::string, Pose2>>& robots,
    const std::vector<std::pair<std::string, Vec2>>& victims, int64_t stamp_ns) {
  namespace M = visualization_msgs::msg::Marker_Constants;
  visualization_msgs::msg::MarkerArray array;
  auto colour = [](const std::string& hex, visualization_msgs::msg::Marker* m) {
    const unsigned v = std::stoul(hex.substr(1), nullptr, 16);
    m->color().r(((v >> 16) & 0xff) / 255.0f);
    m->color().g(((v >> 8) & 0xff) / 255.0f);
    m->color().b((v & 0xff) / 255.0f);
    m->color().a(1.0f);
  };
  std::map<int, visualization_msgs::msg::Marker> per_robot;
  for (const MergedSegment& s : segments) {
    auto [it, fresh] = per_robot.try_emplace(s.first_robot);
    visualization_msgs::msg::Marker& m = it->second;
    if (fresh) {
      m.header(Header(stamp_ns, "map"));
      m.ns("station/map");
      m.id(s.first_robot);
      m.type(M::LINE_LIST);
      m.action(M::ADD);
      m.pose().orientation().w(1.0);
      m.scale().x(0.05);
      colour(RobotColour(s.first_robot), &m);
    }
    m.points().push_back(Point(s.segment.start));
    m.points().push_back(Point(s.segment.end));
  }
  for (auto& [index, m] : per_robot) array.markers().push_back(m);
  int32_t id = 0;
  for (const auto& [name, pose] : robots) {
    visualization_msgs::msg::Marker m;
    m.header(Header(stamp_ns, "map"));
    m.ns("station/robots");
    m.id(id++);
    m.type(M::ARROW);
    m.action(M::ADD);
    m.pose(ToPose(pose.position, pose.yaw_rad));
    m.scale().x(0.6);
    m.scale().y(0.15);
    m.scale().z(0.15);
    colour("#2050ff", &m);
    m.text(name);
    array.markers().push_back(m);
  }
  id = 0;
  for (const auto& [name, position] : victims) {
    visualization_msgs::msg::Marker m;
    m.header(Header(stamp_ns, "map"));
    m.ns("station/victims");
    m.id(id++);
    m.type(M::SPHERE);
    m.action(M::ADD);
    m.pose(ToPose(position, 0.0));
    m.scale().x(0.4);
    m.scale().y(0.4);
    m.scale().z(0.4);
    colour("#ff0000", &m);
    m.text(name);
    array.markers().push_back(m);
  }
  return array;
}

}  // namespace saviour::comstation
