#include "navigation_node.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <sstream>

#include "conversion.h"
#include "saviour/dds/message_conversions.h"

namespace saviour::navigation {
namespace {

std::chrono::nanoseconds PeriodOf(double rate_hz) {
  return std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz));
}

// The navigator's options for this robot's team: itself and every other id of --team.
NavigatorOptions WithTeamSize(const NavigationNodeOptions& options) {
  std::set<std::string> team(options.teammates.begin(), options.teammates.end());
  team.insert(options.robot_id);
  NavigatorOptions navigator = options.navigator;
  navigator.team_size = static_cast<int>(team.size());
  return navigator;
}

}  // namespace

NavigationNode::NavigationNode(const NavigationNodeOptions& options)
    : options_(options), navigator_(WithTeamSize(options)) {}

Result<std::unique_ptr<NavigationNode>> NavigationNode::Create(
    const NavigationNodeOptions& options) {
  std::unique_ptr<NavigationNode> node(new NavigationNode(options));
  if (Status s = node->Init(); !s.ok()) return s;
  return node;
}

template <class T, class F>
Status NavigationNode::Subscribe(std::shared_ptr<void>* keep, const std::string& topic,
                                 const char* qos, F on) {
  auto subscription = node_->CreateSubscription<T>(
      topic, qos, [this, on](const T& msg, const dds::SampleInfo&) { (this->*on)(msg); });
  if (!subscription.ok()) return subscription.status();
  *keep = subscription.value();
  return Status();
}

Status NavigationNode::Init() {
  dds::NodeOptions node_options = options_.node;
  if (node_options.name.empty()) node_options.name = "navigation";
  node_options.namespace_ = "/" + options_.robot_id;
  auto node = dds::Node::Create(node_options);
  if (!node.ok()) return node.status();
  node_ = std::move(node).value();

  auto cmd_vel = node_->CreatePublisher<geometry_msgs::msg::Twist>("cmd_vel", "teleop");
  if (!cmd_vel.ok()) return cmd_vel.status();
  cmd_vel_pub_ = cmd_vel.value();
  auto status = node_->CreatePublisher<saviour_msgs::msg::RobotStatus>("status", "status");
  if (!status.ok()) return status.status();
  status_pub_ = status.value();
  auto repellers = node_->CreatePublisher<geometry_msgs::msg::PoseArray>("repellers", "state");
  if (!repellers.ok()) return repellers.status();
  repellers_pub_ = repellers.value();
  auto markers = node_->CreatePublisher<visualization_msgs::msg::MarkerArray>("navigation/markers",
                                                                              "sensor_data");
  if (!markers.ok()) return markers.status();
  markers_pub_ = markers.value();

  using Self = NavigationNode;
  std::vector<Status> results;
  auto keep = [this]() {
    subscriptions_.emplace_back();
    return &subscriptions_.back();
  };
  results.push_back(
      Subscribe<sensor_msgs::msg::LaserScan>(keep(), "scan", "sensor_data", &Self::OnScan));
  results.push_back(
      Subscribe<geometry_msgs::msg::PoseStamped>(keep(), "pose", "state", &Self::OnPose));
  results.push_back(Subscribe<saviour_msgs::msg::OperatorCommand>(keep(), "command", "command",
                                                                  &Self::OnCommand));
  results.push_back(
      Subscribe<saviour_msgs::msg::VictimReport>(keep(), "victims", "events", &Self::OnVictim));
  results.push_back(Subscribe<saviour_msgs::msg::VictimReport>(keep(), "/station/victims", "events",
                                                               &Self::OnVictim));
  results.push_back(Subscribe<saviour_msgs::msg::VictimReport>(keep(), "victim_cues", "sensor_data",
                                                               &Self::OnVictimCue));
  for (const std::string& teammate : options_.teammates) {
    if (teammate == options_.robot_id) continue;
    results.push_back(Subscribe<saviour_msgs::msg::RobotStatus>(keep(), "/" + teammate + "/status",
                                                                "status", &Self::OnTeammate));
    results.push_back(Subscribe<saviour_msgs::msg::VictimReport>(
        keep(), "/" + teammate + "/victims", "events", &Self::OnVictim));
  }
  for (const Status& s : results) {
    if (!s.ok()) return s;
  }
  // Inputs handled inline (no handler of their own worth naming).
  auto segments = node_->CreateSubscription<saviour_msgs::msg::MapSegment>(
      "map_segments", "segments", [this](const saviour_msgs::msg::MapSegment& msg, auto&) {
        navigator_.AddWalls(FromLineSegments(msg.segments()));
      });
  if (!segments.ok()) return segments.status();
  subscriptions_.push_back(segments.value());
  auto map = node_->CreateSubscription<saviour_msgs::msg::SegmentMap>(
      "segment_map", "state", [this](const saviour_msgs::msg::SegmentMap& msg, auto&) {
        navigator_.SetWalls(FromLineSegments(msg.segments()));
      });
  if (!map.ok()) return map.status();
  subscriptions_.push_back(map.value());
  auto teleop = node_->CreateSubscription<geometry_msgs::msg::Twist>(
      "teleop", "teleop", [this](const geometry_msgs::msg::Twist& msg, auto&) {
        if (!std::isfinite(msg.linear().x()) || !std::isfinite(msg.angular().z())) {
          return Bad("teleop velocity is not finite");
        }
        navigator_.SetTeleop(msg.linear().x(), msg.angular().z(), Now());
      });
  if (!teleop.ok()) return teleop.status();
  subscriptions_.push_back(teleop.value());
  auto battery = node_->CreateSubscription<sensor_msgs::msg::BatteryState>(
      "battery", "sensor_data", [this](const sensor_msgs::msg::BatteryState& msg, auto&) {
        battery_fraction_ = msg.percentage();
        battery_voltage_ = msg.voltage();
      });
  if (!battery.ok()) return battery.status();
  subscriptions_.push_back(battery.value());
  auto links = node_->CreateSubscription<saviour_msgs::msg::LinkReport>(
      "links", "state", [this](const saviour_msgs::msg::LinkReport& msg, auto&) {
        navigator_.SetNeighbours(FromLinkReport(msg, positions_));
      });
  if (!links.ok()) return links.status();
  subscriptions_.push_back(links.value());

  if (std::isfinite(options_.station_x_m) && std::isfinite(options_.station_y_m)) {
    positions_["station"] = Vec2(options_.station_x_m, options_.station_y_m);
  }
  timers_.push_back(node_->CreateTimer(PeriodOf(options_.control_rate_hz), [this] { Control(); }));
  timers_.push_back(
      node_->CreateTimer(PeriodOf(options_.status_rate_hz), [this] { PublishStatus(); }));
  timers_.push_back(node_->CreateTimer(PeriodOf(options_.markers_rate_hz), [this] {
    if (pose_) {
      Report(markers_pub_->Publish(
                 ForceMarkers(options_.robot_id, *pose_, last_output_.forces, node_->NowNs())),
             "markers");
    }
  }));
  return Status();
}

double NavigationNode::Now() const { return static_cast<double>(node_->NowNs()) * 1e-9; }

void NavigationNode::Bad(const std::string& what) {
  ++counters_.bad_inputs;
  node_->logger().Warn("ignored: {} (bad inputs so far: {})", what, counters_.bad_inputs);
}

void NavigationNode::Report(const Status& status, const char* topic) {
  // A failed publish is logged and the node goes on; the next cycle tries again.
  if (!status.ok()) node_->logger().Warn("publishing {} failed: {}", topic, status.message());
}

void NavigationNode::OnScan(const sensor_msgs::msg::LaserScan& msg) {
  if (!std::isfinite(msg.angle_min()) || !std::isfinite(msg.angle_increment()) ||
      msg.angle_increment() == 0 || msg.ranges().empty()) {
    return Bad("scan without a valid geometry");
  }
  ++counters_.scans;
  scan_stamp_s_ = static_cast<double>(dds::StampToNs(msg.header().stamp())) * 1e-9;
  navigator_.SetScan(msg.angle_min(), msg.angle_increment(), msg.ranges(), msg.range_max(),
                     scan_stamp_s_);
  // Self-detected contact: a return inside the robot's disc.
  bool contact = false;
  for (float range : msg.ranges()) {
    contact = contact || (std::isfinite(range) && range > msg.range_min() &&
                          range < options_.navigator.field.robot_radius_m);
  }
  if (contact && !in_contact_) ++counters_.collisions;
  in_contact_ = contact;
}

void NavigationNode::OnPose(const geometry_msgs::msg::PoseStamped& msg) {
  Result<Pose2> pose = FromPoseStamped(msg);
  if (!pose.ok()) return Bad(pose.status().message());
  ++counters_.poses;
  pose_ = pose.value();
  navigator_.SetPose(pose.value(), Now());
}

void NavigationNode::OnCommand(const saviour_msgs::msg::OperatorCommand& msg) {
  if (msg.robot_id() != options_.robot_id) return;  // another robot's order
  Result<Order> order = FromOperatorCommand(msg);
  if (!order.ok())
    return Bad("command " + std::to_string(msg.command_id()) + ": " + order.status().message());
  ++counters_.commands;
  last_command_id_ = msg.command_id();
  navigator_.HandleOrder(order.value());
  node_->logger().Info("command {} from '{}' accepted: mode now {}", msg.command_id(), msg.issuer(),
                       static_cast<int>(navigator_.mode()));
}

void NavigationNode::OnVictim(const saviour_msgs::msg::VictimReport& msg) {
  const auto& p = msg.position();
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(msg.confidence())) {
    return Bad("victim report " + msg.victim_id() + " is not finite");
  }
  navigator_.SetVictim(msg.victim_id(), Victim{Vec2(p.x(), p.y()), msg.confidence()});
}

void NavigationNode::OnVictimCue(const saviour_msgs::msg::VictimReport& msg) {
  const auto& p = msg.position();
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return Bad("victim cue is not finite");
  navigator_.SetVictimCue(Vec2(p.x(), p.y()), Now());
}

void NavigationNode::OnTeammate(const saviour_msgs::msg::RobotStatus& msg) {
  Result<Pose2> pose = FromPose(msg.pose());
  if (!pose.ok()) return Bad("status of " + msg.robot_id() + ": " + pose.status().message());
  positions_[msg.robot_id()] = pose.value().position;
  navigator_.SetTeammate(
      msg.robot_id(), pose.value().position,
      msg.mode() == saviour_msgs::msg::RobotStatus_Constants::MODE_STOPPED_AT_VICTIM);
}

void NavigationNode::Control() {
  const double now = Now();
  if (std::isfinite(scan_stamp_s_)) {
    const double age = now - scan_stamp_s_;
    counters_.max_scan_age_s = std::max(counters_.max_scan_age_s, age);
    if (age > options_.navigator.safety.reaction_time_s) ++counters_.stale_scan_controls;
  }
  last_output_ = navigator_.Update(now);
  if (last_output_.safety_limited) ++counters_.safety_stops;
  geometry_msgs::msg::Twist twist;
  twist.linear().x(last_output_.linear_mps);
  twist.angular().z(last_output_.angular_rps);
  const Status sent = cmd_vel_pub_->Publish(twist);
  if (sent.ok()) ++counters_.cmd_vel_sent;
  Report(sent, "cmd_vel");
  if (last_output_.new_repeller) {
    Report(repellers_pub_->Publish(ToPoseArray(navigator_.repellers(), node_->NowNs())),
           "repellers");
  }
}

void NavigationNode::PublishStatus() {
  saviour_msgs::msg::RobotStatus status;
  status.robot_id(options_.robot_id);
  status.header().stamp(dds::StampFromNs(node_->NowNs()));
  status.header().frame_id("map");
  status.mode(static_cast<uint8_t>(navigator_.mode()));
  status.battery_fraction(battery_fraction_);
  status.battery_voltage(battery_voltage_);
  namespace C = saviour_msgs::msg::RobotStatus_Constants;
  if (!pose_) {
    status.health(C::HEALTH_WARN);
    status.health_detail("no SLAM pose yet");
  } else if (std::isfinite(battery_fraction_) && battery_fraction_ < 0.15f) {
    status.health(C::HEALTH_WARN);
    status.health_detail("battery low");
  } else {
    status.health(C::HEALTH_OK);
  }
  status.collisions(counters_.collisions);
  status.last_command_id(last_command_id_);
  if (pose_) {
    status.pose().position().x(pose_->position.x());
    status.pose().position().y(pose_->position.y());
    status.pose().orientation(dds::QuaternionFromYaw(pose_->yaw));
  } else {
    status.pose().orientation().w(1.0);
  }
  Report(status_pub_->Publish(status), "status");
}

std::string NavigationNode::Summary() const {
  std::ostringstream out;
  out << "scans " << counters_.scans << ", poses " << counters_.poses << ", commands "
      << counters_.commands << ", cmd_vel " << counters_.cmd_vel_sent << ", safety stops "
      << counters_.safety_stops << ", bad inputs " << counters_.bad_inputs
      << ", self-detected collisions " << counters_.collisions << ", scan age max "
      << counters_.max_scan_age_s << " s (" << counters_.stale_scan_controls
      << " controls over the reaction time), repellers " << navigator_.repellers().size()
      << ", cleared " << static_cast<int>(100 * navigator_.coverage().cleared_fraction())
      << " % of " << navigator_.coverage().traversable_cells() << " traversable cells\n";
  return out.str();
}

}  // namespace saviour::navigation
